#!/usr/bin/python3
"""Fragment-size plots from `peridot post fragments`: N(>m) against m with the Grady-Kipp and
Mott fits, and the cumulative number and mass fractions against the equivalent diameter with
the Grady size as a line.

usage: python/peridot/plot_fragments.py OUT_DIR [--stats OUT_DIR/fragment_stats] [--step N] [-o PNG]

Reads STATS/summary_step_N.json and STATS/distribution_step_N.csv (the newest step when --step
is not given) and writes STATS/fragments_step_N.png (or -o). Uses Debian's python3-numpy and
python3-matplotlib.
"""
import argparse
import csv
import glob
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out_dir")
    ap.add_argument("--stats", default=None, help="folder of post fragments' files")
    ap.add_argument("--step", type=int, default=None, help="step (default: the newest)")
    ap.add_argument("-o", "--output", default=None, help="PNG path")
    args = ap.parse_args()
    stats = args.stats or os.path.join(args.out_dir, "fragment_stats")
    if args.step is None:
        found = sorted(glob.glob(os.path.join(stats, "summary_step_*.json")))
        if not found:
            sys.exit(f"{stats} holds no summary_step_N.json: run `peridot post fragments` first")
        summary_path = found[-1]
    else:
        summary_path = os.path.join(stats, f"summary_step_{args.step:08d}.json")
    if not os.path.exists(summary_path):
        sys.exit(f"{summary_path} does not exist: run `peridot post fragments` first")
    with open(summary_path) as f:
        s = json.load(f)
    step = s["step"]
    dist_path = os.path.join(stats, f"distribution_step_{step:08d}.csv")
    with open(dist_path) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{dist_path} has no fragments to plot")
    m = np.array([float(r["mass"]) for r in rows])
    d = np.array([float(r["equivalent_diameter"]) for r in rows])
    n_ge = np.array([float(r["count_at_least"]) for r in rows])
    fm = np.array([float(r["mass_fraction"]) for r in rows])

    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    a.semilogy(m, n_ge, "k.", label=f"fragments ({s['counted']})")
    mm = np.linspace(0, m.max(), 200)
    gk, mo = s["grady_kipp"], s["mott"]
    a.semilogy(mm, gk["n0"] * np.exp(-mm / gk["mu"]), "C0-",
               label=f"Grady-Kipp, mu = {gk['mu']:.3g} kg (KS {gk['ks']:.2f})")
    a.semilogy(mm, mo["n0"] * np.exp(-(mm / mo["mu"]) ** mo["beta"]), "C3--",
               label=f"Mott 1/{round(1 / mo['beta'])}, mu = {mo['mu']:.3g} kg (KS {mo['ks']:.2f})")
    a.set_xlabel("fragment mass m (kg)")
    a.set_ylabel("N(>= m)")
    a.set_ylim(0.5, None)
    a.legend(fontsize=8)
    order = np.argsort(d, kind="stable")
    b.step(d[order] * 1e3, np.arange(1, len(d) + 1) / len(d), "k-", where="post",
           label="number fraction")
    b.step(d * 1e3, fm, "C0-", where="post", label="mass fraction (by mass order)")
    if s.get("grady_size"):
        b.axvline(s["grady_size"] * 1e3, color="C3", ls=":",
                  label=f"Grady size {s['grady_size'] * 1e3:.3g} mm")
    b.set_xscale("log")
    b.set_xlabel("equivalent diameter (mm)")
    b.set_ylabel("cumulative fraction")
    b.legend(fontsize=8)
    t = s.get("time")
    fig.suptitle(f"step {step}" + (f", t = {t:.4g} s" if t is not None else "") +
                 f": {s['fragments']} fragments, {s['counted']} counted")
    out = args.output or os.path.join(stats, f"fragments_step_{step:08d}.png")
    fig.savefig(out, dpi=120, bbox_inches="tight")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
