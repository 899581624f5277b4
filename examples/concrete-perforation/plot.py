#!/usr/bin/python3
"""Concrete perforation figures: the projectile's velocity and deceleration against the depth
of its nose tip in the slab (0 at the front face, 178 mm at the back), for each run of
sweep.sh, from history.csv. The deceleration is -dv/dt of the centre-of-mass velocity by
central differences over about 12 mm of travel on either side (the instantaneous contact
force rings from node to node).

usage: examples/concrete-perforation/plot.py RUN_DIR [RUN_DIR ...] [-o perforation.png]
Uses Debian's python3-matplotlib.
"""
import argparse
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SLAB, GAP = 0.178, 0.025  # m: thickness, and the tip's height above the slab at t = 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("-o", "--output", default="perforation.png")
    args = ap.parse_args()
    fig, (a, b) = plt.subplots(2, 1, figsize=(7, 7), sharex=True)
    for run in args.runs:
        with open(os.path.join(run, "history.csv")) as f:
            rows = list(csv.DictReader(f))
        z0 = float(rows[0]["projectile_com_position_z"])
        depth = [(z0 - float(r["projectile_com_position_z"]) - GAP) * 1e3 for r in rows]
        v = [-float(r["projectile_com_velocity_z"]) for r in rows]
        t = [float(r["time"]) for r in rows]
        k = max(1, round(0.012 / (v[0] * (t[1] - t[0]))))  # rows in 12 mm of travel
        g = [(v[max(i - k, 0)] - v[min(i + k, len(v) - 1)])
             / (t[min(i + k, len(v) - 1)] - t[max(i - k, 0)]) / 9.81 / 1e3 for i in range(len(v))]
        label = f"{v[0]:.0f} m/s"
        a.plot(depth, v, label=label)
        b.plot(depth, g, label=label)
    for ax in (a, b):
        ax.axvspan(0, SLAB * 1e3, color="0.92", zorder=0)
        ax.axvline(SLAB * 1e3 / 2, color="0.6", ls=":", lw=1)
    a.set_ylabel("velocity (m/s)")
    b.set_ylabel("deceleration, -dv/dt (1000 g)")
    b.set_xlabel("nose tip depth in the slab (mm); grey: the slab, dotted: its mid-plane")
    a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.output, dpi=110)
    print(args.output)


if __name__ == "__main__":
    main()
