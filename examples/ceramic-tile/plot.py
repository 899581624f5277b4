#!/usr/bin/python3
"""Damage on the tile's front and back faces and the rod's velocity, from a run of a deck here
and `peridot post impact OUT_DIR --faces`. Usage: plot.py OUT_DIR [PNG]"""
import csv
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

out = sys.argv[1]
png = sys.argv[2] if len(sys.argv) > 2 else "damage.png"
meas = json.load(open(f"{out}/impact.json"))
rows = list(csv.DictReader(open(f"{out}/history.csv")))
t = np.array([float(r["time"]) for r in rows]) * 1e6
v = np.array([-float(r["rod_com_velocity_z"]) for r in rows])
fig, ax = plt.subplots(1, 3, figsize=(17, 4.8))
for a, face in zip(ax[:2], ["front", "back"]):
    d = np.loadtxt(f"{out}/impact_{face}.csv", delimiter=",", skiprows=1)
    sc = a.scatter(d[:, 0] * 1e3, d[:, 1] * 1e3, c=d[:, 2], s=2, cmap="inferno", vmin=0, vmax=1)
    m = meas[face]
    a.add_patch(plt.Circle((0, 0), m["hole_radius"] * 1e3, fill=False, color="cyan", lw=1.5))
    a.set_title(f"{face}: hole {m['hole_radius']*1e3:.1f} mm, "
                f"{m['radial_cracks']} cracks", fontsize=10)
    a.set_aspect("equal")
    a.set_xlabel("x (mm)")
    a.set_ylabel("y (mm)")
fig.colorbar(sc, ax=ax[:2], label="damage", shrink=0.8)
ax[2].plot(t, v)
ax[2].axhline(682, ls="--", c="k", label="experiment 682 m/s")
ax[2].axhline(730, ls=":", c="r", label="Peridigm 730 m/s")
ax[2].set_xlabel("t (µs)")
ax[2].set_ylabel("rod velocity (m/s)")
ax[2].set_title(f"rod: exit {meas['exit_velocity']:.0f} m/s at t = {meas['time']*1e6:.1f} µs")
ax[2].legend()
fig.savefig(png, dpi=90, bbox_inches="tight")
