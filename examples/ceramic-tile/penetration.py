#!/usr/bin/python3
"""Tile nodes that got inside the rod, frame by frame: a tile node in the rod's core (within
`core` of its axis) with a rod node more than a contact radius below it and another more than a
contact radius above it, both within half a rod spacing laterally. Usage: penetration.py OUT_DIR
[rod_block tile_block core rc half_spacing]"""
import re
import sys

import numpy as np


def read_vtu(path):
    raw = open(path, "rb").read()
    head, _, data = raw.partition(b'<AppendedData encoding="raw">')
    data = data[data.index(b"_") + 1:]
    arrays = {}
    for m in re.finditer(rb'<DataArray type="(\w+)" Name="(\w+)" NumberOfComponents="(\d+)" '
                         rb'format="appended" offset="(\d+)"', head):
        typ, name, nc, off = m.group(1).decode(), m.group(2).decode(), int(m.group(3)), int(m.group(4))
        n = int.from_bytes(data[off:off + 8], "little")
        dt = {"Float64": "<f8", "Int32": "<i4", "Int64": "<i8"}[typ]
        a = np.frombuffer(data[off + 8:off + 8 + n], dtype=dt)
        arrays[name] = a.reshape(-1, nc) if nc > 1 else a
    return arrays


out = sys.argv[1]
rod_b, tile_b = (int(sys.argv[2]), int(sys.argv[3])) if len(sys.argv) > 3 else (1, 0)
core, rc, half = (float(v) for v in sys.argv[4:7]) if len(sys.argv) > 6 else (2.0e-3, 1.0e-3, 0.2e-3)
frames = re.findall(r'file="([^"]+)"', open(f"{out}/fields.pvd").read())
for f in frames:
    a = read_vtu(f"{out}/{f}")
    y = a["Points"] + a["displacement"]
    blk = a["block"]
    rod, tile = y[blk == rod_b], y[blk == tile_b]
    axis = rod[:, :2].mean(axis=0)
    nose = rod[:, 2].min()
    cand = tile[np.hypot(tile[:, 0] - axis[0], tile[:, 1] - axis[1]) < core]
    cand = cand[(cand[:, 2] > nose) & (cand[:, 2] < rod[:, 2].max())]
    deepest, count = 0.0, 0
    for p in cand:
        near = rod[np.hypot(rod[:, 0] - p[0], rod[:, 1] - p[1]) < half]
        if near.size and (near[:, 2] < p[2] - rc).any() and (near[:, 2] > p[2] + rc).any():
            count += 1
            deepest = max(deepest, p[2] - nose)
    print(f"{f}: rod nose z = {nose*1e3:.2f} mm, {count} tile nodes inside the rod, deepest "
          f"{deepest*1e3:.2f} mm above the nose")
