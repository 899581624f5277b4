#!/usr/bin/env python3
"""The mixed-mode fracture envelope of the PMMA specimens: K_II/K_IC against K_I/K_IC.

usage: envelope.py [--senb OUT|N] [--mmb-d4 OUT|N] [--mmb-d8 OUT|N] [--a4pb-c6 OUT|N]
                   [--a4pb-c3 OUT|N] [--cens OUT|N] [-o envelope.png] [--csv envelope.csv]

Each specimen's initiation load comes from a run folder (its history.csv: the peak load of
the bend specimens, the CENS initiation of ../pmma-cens/cens_plot.py) or is given in newtons.
Two sets of points:
- handbook: K from the specimens' published shape factors, as the seed did: SEN(B) by ISO
  13586, A4PB by He & Hutchinson 2000 (K_II) with the pure-bending factor at M = Qc (K_I),
  MMB by beam theory at the notch (the moment (P/2)(S/2 - d) through the pure-bending factor,
  the shear P/2 through He & Hutchinson's K_II factor; Fett 2008's tables were not at hand);
  CENS by its computed factor (no handbook one) scaled by the SEN(B)'s handbook/computed ratio.
  Normalised by the SEN(B)'s K_IC by ISO 13586.
- computed: K_I/P and K_II/P of every specimen from linear-elastic Peridot runs of its deck
  (shape_factors.json from shape_factors.py: J from `peridot post jintegral`, the mode split
  from the crack-face displacements), normalised by the SEN(B)'s K_IC computed the same way.
A specimen run at another horizon than the SEN(B) (the A4PB decks: 1.51 mm against 0.754 mm)
is normalised by K_IC sqrt(delta/delta_SENB): s_c fixed, the model's G0 grows with delta.
The lines are the classical criteria: maximum tangential stress (Erdogan & Sih 1963) and the
energy release rate G = G_IC with equal toughness in both modes, (K_I^2 + K_II^2) = K_IC^2.
The experiment's initiation loads are not in shared/REFERENCE.md, so no measured points.
"""
import argparse
import csv
import json
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "pmma-a4pb"))
sys.path.insert(0, os.path.join(HERE, "..", "pmma-cens"))
from a4pb_plot import a4pb_k, f_bending, f_shear, history as a4pb_history  # noqa: E402
from cens_plot import initiation as cens_initiation, load_curve as cens_curve  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DELTA_FINE, DELTA_A4PB = 3.015 * 2.5e-4, 3.015 * 5.0e-4
# The loads the examples' READMEs report (measured 2026-12-18: roller supports, the LPS after the
# lpsenergy fix), when no run folder is given.
DEFAULT_LOADS = {"senb": 74.33, "mmb-d4": 82.3, "mmb-d8": 122.3}


def f_senb(alpha):
    return (6 * math.sqrt(alpha) * (1.99 - alpha * (1 - alpha) * (2.15 - 3.93 * alpha + 2.7 * alpha**2))
            / ((1 + 2 * alpha) * (1 - alpha) ** 1.5))


def mmb_k(P, d, W=0.008, B=0.004, a=0.0024, S=0.032):
    """Beam theory at the notch of the offset three-point bend: (K_I, K_II)."""
    M = P / 2 * (S / 2 - d)
    alpha = a / W
    k1 = 6 * M * math.sqrt(math.pi * a) * f_bending(alpha) / (W * W * B)
    k2 = P / 2 / (B * math.sqrt(W)) * f_shear(alpha)
    return k1, k2


def load_of(name, value):
    """(initiation load, horizon): a number (the deck's horizon), or read from a run folder."""
    deck_horizon = DELTA_A4PB if name.startswith("a4pb") else DELTA_FINE
    if value is None:
        value = DEFAULT_LOADS.get(name)
        if value is None:
            return None, None
    if not os.path.isdir(str(value)):
        return float(value), deck_horizon
    out = str(value)
    horizon = json.load(open(os.path.join(out, "run.json")))["blocks"][0]["horizon"]
    if name.startswith("a4pb"):
        return max(r[1] for r in a4pb_history(out)), horizon
    if name == "cens":
        d, P, broken = cens_curve(out)
        k, _, _ = cens_initiation(out, broken)
        return float(P[k]), horizon
    rows = list(csv.DictReader(open(os.path.join(out, "history.csv"))))
    return max(-float(r["load_pin_reaction_y"]) for r in rows), horizon


def mts_line(n=200):
    """Maximum tangential stress: points (K_I/K_IC, K_II/K_IC) from pure I to pure II."""
    pts = []
    for theta in np.linspace(0, -math.acos(1 / 3), n):
        # K_I sin(theta) + K_II (3 cos(theta) - 1) = 0 fixes the ratio
        k1, k2 = 1.0, (-math.sin(theta) / (3 * math.cos(theta) - 1) if theta != 0 else 0.0)
        if abs(3 * math.cos(theta) - 1) < 1e-12:
            k1, k2 = 0.0, 1.0
        c = math.cos(theta / 2)
        s = c * (k1 * c * c - 1.5 * k2 * math.sin(theta))
        pts.append((k1 / s, k2 / s, math.degrees(theta)))
    return np.array(pts)


def mts_kink(k1, k2):
    """The MTS kink angle (degrees, negative for K_II > 0) for the mix K_I, K_II."""
    if abs(k2) < 1e-15 * max(abs(k1), 1):
        return 0.0
    r = k1 / k2
    return math.degrees(2 * math.atan((r - math.copysign(math.sqrt(r * r + 8), k2)) / 4))


def main():
    ap = argparse.ArgumentParser()
    for name in ["senb", "mmb-d4", "mmb-d8", "a4pb-c6", "a4pb-c3", "cens"]:
        ap.add_argument("--" + name, help="run folder or load in N")
    ap.add_argument("--factors", default=os.path.join(HERE, "shape_factors.json"))
    ap.add_argument("-o", "--output", default="envelope.png")
    ap.add_argument("--csv", default="envelope.csv")
    args = ap.parse_args()
    factors = json.load(open(args.factors))
    got = {n: load_of(n, getattr(args, n.replace("-", "_"))) for n in
           ["senb", "mmb-d4", "mmb-d8", "a4pb-c6", "a4pb-c3", "cens"]}
    loads = {n: v[0] for n, v in got.items()}
    if loads["senb"] is None or abs(got["senb"][1] - DELTA_FINE) > 1e-9:
        raise SystemExit("the SEN(B) load (of the example's deck, delta = 0.754 mm) is needed to "
                         "normalise")
    kic_hb = loads["senb"] / (0.004 * math.sqrt(0.008)) * f_senb(0.3)
    kic_pd = loads["senb"] * factors["senb"]["KI_per_N"]
    bias = f_senb(0.3) / (0.004 * math.sqrt(0.008)) / factors["senb"]["KI_per_N"]
    rows = []
    for name, P in loads.items():
        if P is None:
            continue
        scale = math.sqrt(got[name][1] / DELTA_FINE)
        f = factors[name]
        kp = (P * f["KI_per_N"], abs(P * f["KII_per_N"]))
        if name == "senb":
            kh = (kic_hb, 0.0)
        elif name.startswith("mmb"):
            kh = mmb_k(P, {"mmb-d4": 0.004, "mmb-d8": 0.008}[name])
        elif name.startswith("a4pb"):
            kh = a4pb_k(P, {"a4pb-c6": 0.006, "a4pb-c3": 0.003}[name])
        else:
            kh = (kp[0] * bias, kp[1] * bias)
        rows.append((name, P, kh[0] / (kic_hb * scale), kh[1] / (kic_hb * scale),
                     kp[0] / (kic_pd * scale), kp[1] / (kic_pd * scale), mts_kink(*kp)))
    with open(args.csv, "w") as out:
        out.write("specimen,load_N,KI_hb,KII_hb,KI_pd,KII_pd,mts_kink_deg\n")
        for r in rows:
            out.write(",".join([r[0]] + [f"{v:.5g}" for v in r[1:]]) + "\n")
    print(f"K_IC (SEN(B), {loads['senb']:.4g} N): ISO 13586 {kic_hb / 1e6:.4g}, computed "
          f"{kic_pd / 1e6:.4g} MPa m^0.5")
    print("specimen    load (N)   K_I/K_IC  K_II/K_IC (handbook)   K_I/K_IC  K_II/K_IC (computed)"
          "   MTS kink for the computed mix")
    for r in rows:
        print(f"{r[0]:9s} {r[1]:9.1f}   {r[2]:8.3f}  {r[3]:8.3f}              {r[4]:8.3f}  "
              f"{r[5]:8.3f}              {r[6]:6.1f} deg")
    mts = mts_line()
    t = np.linspace(0, math.pi / 2, 100)
    plt.figure(figsize=(5.2, 4.6))
    plt.plot(mts[:, 0], mts[:, 1], "k-", label="max. tangential stress (Erdogan & Sih)")
    plt.plot(np.cos(t), np.sin(t), "k--", label="G = G_c, equal toughness")
    markers = {"senb": "o", "mmb-d4": "s", "mmb-d8": "D", "a4pb-c6": "^", "a4pb-c3": "v",
               "cens": "*"}
    for r in rows:
        plt.plot(r[2], r[3], markers[r[0]], color="C0", ms=8 if r[0] != "cens" else 12)
        plt.plot(r[4], r[5], markers[r[0]], color="C3", mfc="none", ms=8 if r[0] != "cens" else 12)
        plt.annotate(r[0], (r[4], r[5]), textcoords="offset points", xytext=(5, 3), fontsize=7)
    plt.plot([], [], "o", color="C0", label="Peridot, handbook shape factors")
    plt.plot([], [], "o", color="C3", mfc="none", label="Peridot, computed shape factors")
    plt.xlabel("K_I / K_IC")
    plt.ylabel("K_II / K_IC")
    plt.xlim(0, 1.3)
    plt.ylim(0, 1.3)
    plt.gca().set_aspect("equal")
    plt.grid(alpha=0.3)
    plt.legend(fontsize=7, loc="upper right")
    plt.title("PMMA mixed-mode envelope (2D plane-strain LPS, s_c = 1.3e-2)", fontsize=9)
    plt.tight_layout()
    plt.savefig(args.output, dpi=120)


if __name__ == "__main__":
    main()
