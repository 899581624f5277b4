#!/usr/bin/python3
"""Blast panel figures: the damage on the section y = 0 of the last frame of each run, and the
back face's mid-point deflection (history column centre_disp_z) against time.

usage: examples/blast-panel/plot.py OUT_DIR [OUT_DIR ...] [-o blast-panel.png]
Uses scripts/plot_damage.py's reader and Debian's python3-numpy and python3-matplotlib.
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
from plot_damage import frames, read_vtu  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out_dirs", nargs="+")
    ap.add_argument("-o", "--output", default="blast-panel.png")
    args = ap.parse_args()
    n = len(args.out_dirs)
    fig, axes = plt.subplots(n + 1, 1, figsize=(8, 2.2 * n + 3))
    for k, run in enumerate(args.out_dirs):
        t, f = frames(run)[-1]
        pts, a = read_vtu(f)
        X = pts - a["displacement"]
        h = float(np.cbrt(np.median(a["volume"])))
        near = np.abs(X[:, 1]) < 0.6 * h
        ax = axes[k]
        sc = ax.scatter(X[near, 0] * 1e3, X[near, 2] * 1e3, c=a["damage"][near], s=9, marker="s",
                        cmap="inferno", vmin=0, vmax=1)
        ax.set_aspect("equal")
        ax.set_title(f"{os.path.basename(run.rstrip('/'))}: damage on y = 0 at t = {t * 1e3:.2f} ms"
                     " (load on the top face)", fontsize=9)
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("z (mm)")
        fig.colorbar(sc, ax=ax, fraction=0.02)
        with open(os.path.join(run, "history.csv")) as fh:
            rows = list(csv.DictReader(fh))
        axes[n].plot([float(r["time"]) * 1e3 for r in rows],
                     [float(r["centre_disp_z"]) * 1e3 for r in rows],
                     label=os.path.basename(run.rstrip("/")))
    axes[n].set_xlabel("t (ms)")
    axes[n].set_ylabel("back-face mid-point w (mm)")
    axes[n].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.output, dpi=110)
    print(args.output)


if __name__ == "__main__":
    main()
