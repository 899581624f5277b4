#!/usr/bin/env python3
"""The full ceramic tile (examples/ceramic-tile/ceramic-tile.yaml) with its nodes in a node file:
the tile's and the rod's lattices as build_problem generates them (lattice.cpp: n = round(extent /
dx) points per axis centred on the shape's box), jittered by +-5 % of dx (numpy's generator, not
Peridot's stream), written as "x y z block volume" lines (block 1 the tile, 2 the rod; 17
significant digits, which read back exactly), and the deck with `nodes: {file: ..., block_id: N}`
in place of the shapes. For bench/mpi/setup.sh: the setup of a node-file model of 436,350 nodes.

Usage: tile_node_file.py OUT_DIR   (writes OUT_DIR/tile.nodes and OUT_DIR/ceramic-tile-nodes.yaml)
"""
import os
import re
import sys

import numpy as np

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
out = sys.argv[1]
os.makedirs(out, exist_ok=True)
rng = np.random.default_rng(1)


def grid(lo, hi, dx):
    axes = []
    for a, b in zip(lo, hi):
        n = max(1, int(np.floor((b - a) / dx + 0.5)))
        first = 0.5 * (a + b) - 0.5 * (n - 1) * dx
        axes.append(first + dx * np.arange(n))
    z, y, x = np.meshgrid(axes[2], axes[1], axes[0], indexing="ij")
    return np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1)


tile_dx, rod_dx = 6.72e-4, 4.0e-4
tile = grid([-0.0504, -0.0504, 0], [0.0504, 0.0504, 0.0127], tile_dx)
rod = grid([-3.0e-3, -3.0e-3, 0.0149], [3.0e-3, 3.0e-3, 0.0349], rod_dx)
rod = rod[np.hypot(rod[:, 0], rod[:, 1]) <= 3.0e-3 * (1 + 1e-9)]
with open(os.path.join(out, "tile.nodes"), "w") as f:
    f.write("# x y z block volume: the ceramic tile (block 1) and the rod (block 2)\n")
    for pts, dx, block in ((tile, tile_dx, 1), (rod, rod_dx, 2)):
        pts = pts + rng.uniform(-0.05 * dx, 0.05 * dx, pts.shape)
        vol = np.full((len(pts), 1), dx**3)
        ids = np.full((len(pts), 1), block)
        np.savetxt(f, np.hstack([pts, ids, vol]), fmt=["%.17g", "%.17g", "%.17g", "%d", "%.17g"])
print(f"{len(tile)} tile nodes, {len(rod)} rod nodes")

deck = open(os.path.join(root, "examples/ceramic-tile/ceramic-tile.yaml")).read()
deck, n = re.subn(r"shape: \{box: \{min: \[-0.0504, -0.0504, 0\], max: \[0.0504, 0.0504, 0.0127\]\}\}",
                  "nodes: {file: tile.nodes, block_id: 1}", deck)
deck, m = re.subn(r"shape: \{cylinder: \{base: \[0, 0, 0.0149\], axis: \[0, 0, 1\], radius: 3.0e-3, "
                  r"length: 0.02\}\}", "nodes: {file: tile.nodes, block_id: 2}", deck)
if n != 1 or m != 1:
    sys.exit("tile_node_file.py: the deck's shapes were not found")
deck = deck.replace("jitter: 0.05", "jitter: 0.0")
open(os.path.join(out, "ceramic-tile-nodes.yaml"), "w").write(deck)
