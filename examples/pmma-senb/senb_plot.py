#!/usr/bin/env python3
"""Load-displacement curve of a SEN(B) run and K_IC from its peak (ASTM E399 / ISO 13586).

usage: senb_plot.py OUT_DIR [--W 0.008] [--B 0.004] [--a 0.0024] [--scale 1]
Reads OUT_DIR/history.csv (columns load_pin_reaction_y, load_pin_disp_y), writes
OUT_DIR/load_displacement.csv and OUT_DIR/load_displacement.png, prints the peak load and K_IC.
--scale multiplies the load (2 for a half-thickness model with a symmetry plane).
From the last frame: the crack (nodes with damage > 0.4 above the notch) -- its path (mean x
of each row of nodes, written to OUT_DIR/crack_path.csv) and, per layer z in 3D, the height of
its front (OUT_DIR/crack_front.csv).
"""
import argparse
import csv
import math
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
from plot_damage import read_vtu  # noqa: E402

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def f_senb(alpha):
    """Geometry factor of SEN(B) with S/W = 4: K = P/(B sqrt(W)) f(a/W)."""
    return (6 * math.sqrt(alpha) * (1.99 - alpha * (1 - alpha) * (2.15 - 3.93 * alpha + 2.7 * alpha**2))
            / ((1 + 2 * alpha) * (1 - alpha) ** 1.5))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--W", type=float, default=0.008)
    ap.add_argument("--B", type=float, default=0.004)
    ap.add_argument("--a", type=float, default=0.0024)
    ap.add_argument("--scale", type=float, default=1.0)
    ap.add_argument("--title", default="PMMA SEN(B)")
    ap.add_argument("--no-kic", action="store_true", help="not a SEN(B): report no K_IC")
    args = ap.parse_args()
    rows = list(csv.DictReader(open(os.path.join(args.out, "history.csv"))))
    d = [-float(r["load_pin_disp_y"]) for r in rows]
    P = [-args.scale * float(r["load_pin_reaction_y"]) for r in rows]
    with open(os.path.join(args.out, "load_displacement.csv"), "w") as f:
        f.write("displacement_m,load_N\n")
        for x, y in zip(d, P):
            f.write(f"{x:.9g},{y:.9g}\n")
    k = max(range(len(P)), key=lambda i: P[i])
    alpha = args.a / args.W
    K = P[k] / (args.B * math.sqrt(args.W)) * f_senb(alpha)
    if args.no_kic:
        print(f"peak load {P[k]:.4g} N at {d[k] * 1e3:.4g} mm")
    else:
        print(f"peak load {P[k]:.4g} N at {d[k] * 1e3:.4g} mm; f(a/W = {alpha:.3g}) = "
              f"{f_senb(alpha):.4g}; K_IC = {K / 1e6:.4g} MPa m^0.5")
    plt.figure(figsize=(5, 3.6))
    plt.plot([x * 1e3 for x in d], P, "o-", ms=2.5)
    label = f"peak {P[k]:.1f} N" + ("" if args.no_kic else f": K_IC = {K / 1e6:.3g} MPa√m")
    plt.plot([d[k] * 1e3], [P[k]], "r*", ms=10, label=label)
    plt.xlabel("load-pin displacement (mm)")
    plt.ylabel("load (N)")
    plt.title(args.title)
    plt.legend()
    plt.grid(alpha=0.3)
    plt.tight_layout()
    plt.savefig(os.path.join(args.out, "load_displacement.png"), dpi=120)
    crack(args)


def crack(args):
    pvd = open(os.path.join(args.out, "fields.pvd")).read()
    last = re.findall(r'file="([^"]+)"', pvd)[-1]
    pts, arrays = read_vtu(os.path.join(args.out, last))
    dmg = arrays["damage"]
    x, y, z = pts[:, 0], pts[:, 1], pts[:, 2]
    cracked = (dmg > 0.4) & (y > args.a)
    if not cracked.any():
        print("no crack beyond the notch (damage > 0.4) in", last)
        return
    rows = sorted(set(y[cracked].round(9)))
    with open(os.path.join(args.out, "crack_path.csv"), "w") as f:
        f.write("y_m,mean_x_m,nodes\n")
        for yy in rows:
            sel = cracked & (abs(y - yy) < 1e-9)
            f.write(f"{yy:.6g},{x[sel].mean():.6g},{sel.sum()}\n")
    dev = max(abs(x[cracked & (abs(y - yy) < 1e-9)].mean()) for yy in rows)
    print(f"crack (damage > 0.4) from the notch tip y = {args.a * 1e3:.3g} mm up to y = "
          f"{max(rows) * 1e3:.3g} mm (W = {args.W * 1e3:.3g} mm); largest |mean x| of a row "
          f"{dev * 1e3:.3g} mm")
    layers = sorted(set(z.round(9)))
    with open(os.path.join(args.out, "crack_front.csv"), "w") as f:
        f.write("z_m,front_y_m\n")
        fronts = []
        for zz in layers:
            sel = cracked & (abs(z - zz) < 1e-9)
            fy = y[sel].max() if sel.any() else args.a
            fronts.append(fy)
            f.write(f"{zz:.6g},{fy:.6g}\n")
    if len(layers) > 1:
        print("crack front height by layer z (mm): " +
              ", ".join(f"{zz * 1e3:.3g}: {fy * 1e3:.3g}" for zz, fy in zip(layers, fronts)))


if __name__ == "__main__":
    main()
