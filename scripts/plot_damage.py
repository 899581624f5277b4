#!/usr/bin/python3
"""Damage map of a Peridot frame as a PNG (top view: the largest damage through the thickness).

usage: scripts/plot_damage.py OUT_DIR [--frame N|last] [-o damage.png] [--field damage] [--unroll]

--unroll maps a body of revolution about the z axis onto (arc length at the mean radius, z),
the largest value through the wall, for shells such as the fragmenting cylinder.

Reads the raw-appended .vtu files that `peridot run` writes (no VTK needed); uses Debian's
python3-numpy and python3-matplotlib.
"""
import argparse
import os
import sys
import xml.etree.ElementTree as ET

import numpy as np

TYPES = {"Float64": np.float64, "Int32": np.int32, "Int64": np.int64, "UInt8": np.uint8,
         "UInt32": np.uint32, "UInt64": np.uint64}


def read_vtu(path):
    """Returns (points [n,3], {name: array}) from a Peridot .vtu file."""
    data = open(path, "rb").read()
    marker = data.index(b'<AppendedData encoding="raw">')
    base = data.index(b"_", marker) + 1
    root = ET.fromstring(data[:marker].decode() + "</VTKFile>")
    arrays = {}
    for da in root.iter("DataArray"):
        off = base + int(da.get("offset"))
        nbytes = int(np.frombuffer(data, np.uint64, 1, off)[0])
        a = np.frombuffer(data, TYPES[da.get("type")], nbytes // np.dtype(TYPES[da.get("type")]).itemsize, off + 8)
        ncomp = int(da.get("NumberOfComponents", "1"))
        arrays[da.get("Name")] = a.reshape(-1, ncomp) if ncomp > 1 else a
    return arrays.pop("Points"), arrays


def quasi_static(out_dir):
    """True when the run in out_dir was quasi-static (log.txt says so at the start, and its
    resolved deck at the end): its frame times are then values of the load parameter."""
    try:
        log = open(os.path.join(out_dir, "log.txt")).read()
        return "type: quasi_static" in log or "\nquasi-static: " in log
    except OSError:
        return False


def time_label(out_dir, t):
    return f"load t = {t:.4g}" if quasi_static(out_dir) else f"t = {t * 1e6:.1f} µs"


def frames(out_dir):
    pvd = ET.parse(os.path.join(out_dir, "fields.pvd")).getroot()
    return [(float(d.get("timestep")), os.path.join(out_dir, d.get("file"))) for d in pvd.iter("DataSet")]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out_dir")
    ap.add_argument("--frame", default="last", help="frame index in fields.pvd, or 'last'")
    ap.add_argument("--field", default="damage")
    ap.add_argument("-o", "--output", default=None, help="PNG path (default OUT_DIR/damage.png)")
    ap.add_argument("--unroll", action="store_true", help="unroll a shell about the z axis")
    args = ap.parse_args()
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fr = frames(args.out_dir)
    if not fr:
        sys.exit(f"{args.out_dir}/fields.pvd lists no frame")
    t, path = fr[-1] if args.frame == "last" else fr[int(args.frame)]
    pts, arrays = read_vtu(path)
    if args.field not in arrays:
        sys.exit(f"no field '{args.field}' in {path}; fields: {', '.join(arrays)}")
    val = arrays[args.field]
    if val.ndim > 1:
        val = np.linalg.norm(val, axis=1)
    labels = ("x (mm)", "y (mm)")
    # Nodes are binned on a grid of the lattice spacing (from the node volumes; in 2D the
    # volume is spacing^2 x thickness, so take the closest spacing between nodes instead).
    flat = np.ptp(pts[:, 2]) == 0
    if flat:
        from numpy.linalg import norm
        sample = pts[:: max(1, len(pts) // 200), :2]
        d = norm(sample[:, None, :] - pts[None, :, :2], axis=2)
        d[d == 0] = np.inf
        spacing = float(np.median(d.min(axis=1)))
    else:
        spacing = float(np.cbrt(np.median(arrays["volume"])))
    if args.unroll:
        # (arc length at the mean radius, z) of each node.
        rmean = np.hypot(pts[:, 0], pts[:, 1]).mean()
        s = np.arctan2(pts[:, 1], pts[:, 0]) * rmean
        pts = np.column_stack([s, pts[:, 2], np.zeros(len(s))])
        labels = ("arc length at the mean radius (mm)", "z (mm)")
    # Top view: the largest value over the nodes that share an (x, y) cell of a grid of the
    # lattice spacing anchored at the lowest node, drawn as an image (cells without a node
    # stay blank).
    lo = pts[:, :2].min(axis=0)
    key = np.round((pts[:, :2] - lo) / spacing).astype(np.int64)
    shape = key.max(axis=0) + 1
    grid = np.full((shape[1], shape[0]), -np.inf)
    np.maximum.at(grid, (key[:, 1], key[:, 0]), val)
    grid[np.isneginf(grid)] = np.nan
    extent = [(lo[0] - 0.5 * spacing) * 1e3, (lo[0] + (shape[0] - 0.5) * spacing) * 1e3,
              (lo[1] - 0.5 * spacing) * 1e3, (lo[1] + (shape[1] - 0.5) * spacing) * 1e3]
    width, height = extent[1] - extent[0], extent[3] - extent[2]
    fig, ax = plt.subplots(figsize=(8, 8 * height / max(width, 1e-30) + 0.8))
    sc = ax.imshow(grid, origin="lower", extent=extent, cmap="viridis", interpolation="nearest",
                   vmin=0, vmax=1 if args.field == "damage" else None)
    ax.set_aspect("equal")
    ax.set_xlabel(labels[0])
    ax.set_ylabel(labels[1])
    ax.set_title(f"{args.field}, {time_label(args.out_dir, t)}")
    fig.colorbar(sc, ax=ax, shrink=0.8)
    out = args.output or os.path.join(args.out_dir, f"{args.field}.png")
    fig.savefig(out, dpi=120, bbox_inches="tight")
    print(out)


if __name__ == "__main__":
    main()
