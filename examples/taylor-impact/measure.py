#!/usr/bin/python3
"""Final length and mushroom (impact-face) diameter of a Taylor rod from a run's last frame.

Usage: examples/taylor-impact/measure.py OUT_DIR [OUT_DIR ...]
The rod moves along -z onto the wall z = 0. Final length: the largest z of the deformed nodes
(plus half a spacing, the cell's extent). Mushroom diameter: twice the largest radial distance
of the deformed nodes within one spacing of the wall (plus half a spacing). Also prints the rod's
kinetic energy left and its largest plastic strain.
"""
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import numpy as np  # noqa: E402
from plot_damage import frames, read_vtu  # noqa: E402


def measure(out):
    last = frames(out)[-1]
    pts, arrays = read_vtu(last[1])
    u = arrays["displacement"]
    y = pts + u
    with open(os.path.join(out, "run.json")) as f:
        run = json.load(f)
    vol = arrays["volume"]
    dx = float(np.median(vol)) ** (1.0 / 3.0)
    length = y[:, 2].max() + 0.5 * dx
    near = y[:, 2] < y[:, 2].min() + dx
    radius = np.hypot(y[near, 0], y[near, 1]).max() + 0.5 * dx
    eps = arrays.get("plastic_strain")
    return {"time": last[0], "length_mm": 1e3 * length, "mushroom_diameter_mm": 2e3 * radius,
            "max_plastic_strain": float(eps.max()) if eps is not None else None,
            "wall_seconds": run.get("wall_seconds")}


def main():
    for out in sys.argv[1:]:
        r = measure(out)
        print(f"{out}: t = {r['time'] * 1e6:.1f} us  final length {r['length_mm']:.2f} mm  "
              f"mushroom diameter {r['mushroom_diameter_mm']:.2f} mm  max plastic strain "
              f"{r['max_plastic_strain']}  wall {r['wall_seconds']:.0f} s")


if __name__ == "__main__":
    main()
