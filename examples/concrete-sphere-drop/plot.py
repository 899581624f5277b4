#!/usr/bin/python3
"""Concrete sphere drop figures, one run per grid spacing: the damage on the sphere's x-z
mid-plane at the last frame, the fragments seen from above and from the side (each colour one
fragment, dust grey), the cumulative fragment-size distributions (the seed's figure), and the
centre-of-mass velocity and plate force against time (the rebound).

usage: examples/concrete-sphere-drop/plot.py RUN_DIR [RUN_DIR ...] [-o DIR]
Writes DIR/damage.png, DIR/fragments.png, DIR/fragment-sizes.png and DIR/rebound.png (DIR:
this folder). Reads
each run's history.csv, its last fragments/step_N.csv and fields/step_N.vtu. Uses Debian's
python3-numpy, python3-matplotlib and python3-vtk9.
"""
import argparse
import csv
import glob
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def history(run):
    with open(os.path.join(run, "history.csv")) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def last(run, pattern):
    found = sorted(glob.glob(os.path.join(run, pattern)))
    if not found:
        raise SystemExit(f"{run}: no {pattern}")
    return found[-1]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("-o", "--output", default=os.path.dirname(os.path.abspath(__file__)))
    args = ap.parse_args()
    names = [os.path.basename(r.rstrip("/")) for r in args.runs]

    # Damage on the mid-plane |y| < dx/2.
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy

    fig, axes = plt.subplots(1, len(args.runs), figsize=(5 * len(args.runs), 4.4), squeeze=False)
    for ax, run, name in zip(axes[0], args.runs, names):
        r = vtk.vtkXMLUnstructuredGridReader()
        r.SetFileName(last(run, "fields/step_*.vtu"))
        r.Update()
        g = r.GetOutput()
        X = vtk_to_numpy(g.GetPoints().GetData())  # deformed positions
        u = vtk_to_numpy(g.GetPointData().GetArray("displacement"))
        d = vtk_to_numpy(g.GetPointData().GetArray("damage"))
        vol = vtk_to_numpy(g.GetPointData().GetArray("volume"))
        dx = np.cbrt(np.median(vol))
        ref = X - u
        m = np.abs(ref[:, 1]) < 0.5 * dx
        sc = ax.scatter(1e3 * X[m, 0], 1e3 * X[m, 2], c=d[m], s=12 * (dx / 3.75e-3) ** 2,
                        cmap="inferno", vmin=0, vmax=1)
        ax.set_aspect("equal")
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("z (mm)")
        ax.set_title(f"{name}\ndamage on y = 0", fontsize=9)
        ax.axhline(0, color="k", lw=1)
    fig.colorbar(sc, ax=axes[0].tolist(), label="damage")
    fig.savefig(os.path.join(args.output, "damage.png"), dpi=110)

    # The fragments at the last frame, from above (x-y) and from the side (x-z), the ten
    # largest each in its own colour, the smaller ones black, dust grey.
    fig, axes = plt.subplots(2, len(args.runs), figsize=(5 * len(args.runs), 9), squeeze=False)
    for k, (run, name) in enumerate(zip(args.runs, names)):
        r = vtk.vtkXMLUnstructuredGridReader()
        r.SetFileName(last(run, "fields/step_*.vtu"))
        r.Update()
        g = r.GetOutput()
        X = vtk_to_numpy(g.GetPoints().GetData())
        lab = vtk_to_numpy(g.GetPointData().GetArray("fragment"))
        vol = vtk_to_numpy(g.GetPointData().GetArray("volume"))
        dx = np.cbrt(np.median(vol))
        labels, counts = np.unique(lab[lab >= 0], return_counts=True)
        big = labels[np.argsort(-counts)][:10]
        colour = np.full((len(lab), 4), (0.0, 0.0, 0.0, 1.0))
        colour[lab < 0] = (0.75, 0.75, 0.75, 0.4)
        for c, l in enumerate(big):
            colour[lab == l] = plt.cm.tab10(c)
        order = np.argsort(-X[:, 2])  # from above: the top drawn last
        for row, (a, b, lab_a, lab_b, o) in enumerate(
                [(0, 1, "x", "y", order[::-1]), (0, 2, "x", "z", np.argsort(X[:, 1])[::-1])]):
            ax = axes[row][k]
            ax.scatter(1e3 * X[o, a], 1e3 * X[o, b], c=colour[o], s=4 * (dx / 3.75e-3) ** 2,
                       linewidths=0)
            ax.set_aspect("equal")
            ax.set_xlabel(f"{lab_a} (mm)")
            ax.set_ylabel(f"{lab_b} (mm)")
            ax.set_title(f"{name}: fragments from {'above' if row == 0 else 'the side'}",
                         fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(args.output, "fragments.png"), dpi=110)

    # The cumulative distribution: the mass fraction of the body in fragments smaller than d,
    # dust (nodes of damage >= 0.5, in no fragment) counted below the grid spacing (left); and
    # the fragments alone, as fractions of their own mass (right).
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 4.4))
    for run, name in zip(args.runs, names):
        with open(last(run, "fragments/step_*.csv")) as f:
            rows = list(csv.DictReader(f))
        h = history(run)
        total = h["largest_fragment_mass"][0]  # one fragment at t = 0: the body
        dia = np.sort([float(r["equivalent_diameter"]) for r in rows])
        mass = np.array([float(r["mass"]) for r in rows])[
            np.argsort([float(r["equivalent_diameter"]) for r in rows])]
        dust = h["dust_mass"][-1] / total
        x = np.concatenate([[1.0], 1e3 * dia, [300.0]])
        y = np.concatenate([[dust], dust + np.cumsum(mass) / total, [1.0]])
        a.step(x, y, where="post",
               label=f"{name}: {len(dia)} fragment(s), dust {100 * dust:.0f}%")
        keep = mass > 0
        b.step(np.concatenate([[1e3 * dia[keep][0]], 1e3 * dia[keep], [300.0]]),
               np.concatenate([[0.0], np.cumsum(mass[keep]) / mass.sum(), [1.0]]), where="post",
               label=name)
    for ax in (a, b):
        ax.set_xscale("log")
        ax.set_ylim(0, 1.05)
        ax.set_xlabel("equivalent diameter d (mm)")
        ax.legend(fontsize=8, loc="upper left")
    a.set_xlim(1, 300)
    a.set_xlabel("equivalent diameter d (mm); dust drawn at 1 mm")
    a.set_ylabel("fraction of the body in fragments < d")
    b.set_xlim(10, 300)
    b.set_ylabel("fraction of the fragments' mass, < d")
    fig.tight_layout()
    fig.savefig(os.path.join(args.output, "fragment-sizes.png"), dpi=110)

    # Rebound.
    fig, (a, b) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for run, name in zip(args.runs, names):
        h = history(run)
        a.plot(1e3 * h["time"], h["sphere_com_velocity_z"], label=name)
        b.plot(1e3 * h["time"], -1e-6 * h["plate_force_z"], label=name)
    a.axhline(0, color="k", lw=0.5)
    a.set_ylabel("centre-of-mass velocity v_z (m/s)")
    a.legend()
    b.set_ylabel("force on the plate (MN)")
    b.set_xlabel("t (ms)")
    fig.tight_layout()
    fig.savefig(os.path.join(args.output, "rebound.png"), dpi=110)


if __name__ == "__main__":
    main()
