#!/usr/bin/python3
"""Crack plots from `peridot post cracks` CSVs: a damage map of a frame with the crack paths
drawn over it, and the crack-tip speed (and crack length) versus time.

usage: scripts/plot_cracks.py OUT_DIR [--csv OUT_DIR/cracks] [--frame N|last] [-o PREFIX]
                              [--all-tracks]

Writes PREFIX-map.png and PREFIX-speed.png (PREFIX defaults to CSV_DIR/cracks). The damage map
is the top view of plot_damage.py (the largest damage through the thickness); the paths are
those of the same frame in paths.csv, one colour per seed, tips marked. The speed plot shows,
for each seed given or taken from the deck, its longest-lived tip (all tips of all
seeds, nucleation sites included, with --all-tracks). Uses Debian's
python3-numpy and python3-matplotlib.
"""
import argparse
import csv
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_damage import frames, quasi_static, read_vtu, time_label  # noqa: E402


def read_csv(path):
    if not os.path.exists(path):
        sys.exit(f"{path} does not exist: run `peridot post cracks` first")
    with open(path) as f:
        return list(csv.DictReader(f))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out_dir")
    ap.add_argument("--csv", default=None, help="folder of the CSVs (default OUT_DIR/cracks)")
    ap.add_argument("--frame", default="last", help="frame index in fields.pvd, or 'last'")
    ap.add_argument("-o", "--output", default=None, help="prefix of the PNG files")
    ap.add_argument("--all-tracks", action="store_true", help="speed of every tip of every seed")
    args = ap.parse_args()
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    csv_dir = args.csv or os.path.join(args.out_dir, "cracks")
    prefix = args.output or os.path.join(csv_dir, "cracks")
    paths = read_csv(os.path.join(csv_dir, "paths.csv"))
    tips = read_csv(os.path.join(csv_dir, "tips.csv"))
    fr = frames(args.out_dir)
    if not fr:
        sys.exit(f"{args.out_dir}/fields.pvd lists no frame")
    analysed = sorted({int(r["frame"]) for r in tips})
    k = analysed[-1] if args.frame == "last" else int(args.frame)
    t, path = fr[k]
    pts, arrays = read_vtu(path)
    dmg = arrays["damage"]

    # Top view on the lattice (plane of the two largest extents).
    ext = np.ptp(pts, axis=0)
    w = int(np.argmin(ext)) if ext.min() > 0 else 2
    u, v = [a for a in range(3) if a != w]
    xy = pts[:, [u, v]]
    # The lattice spacing: the median distance to the nearest other column of nodes (a sample
    # of nodes; robust to jittered lattices and to the layers of a 3D plate).
    sample = xy[:: max(1, len(xy) // 300)]
    d = np.linalg.norm(sample[:, None, :] - xy[None, :, :], axis=2)
    d[d < 1e-9 * max(np.ptp(xy), 1e-300)] = np.inf
    spacing = float(np.median(d.min(axis=1))) if len(xy) > 1 else 1.0
    key = np.round((xy - xy.min(axis=0)) / spacing).astype(np.int64)
    cells, inv = np.unique(key, axis=0, return_inverse=True)
    top = np.full(len(cells), -np.inf)
    np.maximum.at(top, inv.reshape(-1), dmg)
    cxy = cells * spacing + xy.min(axis=0)
    aspect = np.ptp(cxy[:, 1]) / max(np.ptp(cxy[:, 0]), 1e-30)
    fig, ax = plt.subplots(figsize=(8, 8 * aspect + 0.8))
    size = (72 * spacing * 1e3 * 8 / max(np.ptp(cxy[:, 0]) * 1e3, 1e-30)) ** 2
    sc = ax.scatter(cxy[:, 0] * 1e3, cxy[:, 1] * 1e3, c=top, s=size, marker="s", cmap="Greys",
                    vmin=0, vmax=1, linewidths=0)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    rows = [r for r in paths if int(r["frame"]) == k]
    for key_b in sorted({(int(r["seed"]), int(r["branch"])) for r in rows}):
        b = [r for r in rows if (int(r["seed"]), int(r["branch"])) == key_b]
        b.sort(key=lambda r: int(r["point"]))
        p = np.array([[float(r["xyz"[u]]), float(r["xyz"[v]])] for r in b]) * 1e3
        ax.plot(p[:, 0], p[:, 1], "-", color=colours[key_b[0] % len(colours)], lw=2)
    for r in tips:
        if int(r["frame"]) == k and float(r["length"]) > 0:
            ax.plot(float(r["xyz"[u]]) * 1e3, float(r["xyz"[v]]) * 1e3, "o", ms=6, mfc="none",
                    color=colours[int(r["seed"]) % len(colours)])
    ax.set_aspect("equal")
    ax.set_xlabel(f"{'xyz'[u]} (mm)")
    ax.set_ylabel(f"{'xyz'[v]} (mm)")
    ax.set_title(f"damage (top view) and crack paths, {time_label(args.out_dir, t)}")
    fig.colorbar(sc, ax=ax, shrink=0.8, label="damage")
    fig.savefig(prefix + "-map.png", dpi=120, bbox_inches="tight")
    print(prefix + "-map.png")

    # Tip speed and crack length over time (over the load parameter in a quasi-static run),
    # one line per tip track.
    qs = quasi_static(args.out_dir)
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    seeds = read_csv(os.path.join(csv_dir, "seeds.csv"))
    named = {int(r["seed"]) for r in seeds if r["origin"] != "nucleation"}
    by_track = {}
    for r in tips:
        by_track.setdefault(int(r["track"]), []).append(r)
    shown = set()
    if args.all_tracks:
        shown = set(by_track)
    else:
        for s in named:
            own = [t for t, rr in by_track.items() if int(rr[0]["seed"]) == s]
            if own:
                shown.add(max(own, key=lambda t: (sum(float(r["length"]) > 0 for r in by_track[t]),
                                                  max(float(r["length"]) for r in by_track[t]))))
    for track in sorted(shown):
        rr = sorted(by_track[track], key=lambda r: float(r["time"]))
        if max(float(r["length"]) for r in rr) == 0:
            continue
        tt = np.array([float(r["time"]) for r in rr]) * (1.0 if qs else 1e6)
        seed = int(rr[0]["seed"])
        col = colours[seed % len(colours)]
        a1.plot(tt, [float(r["speed"]) for r in rr], "o-", color=col, ms=3,
                label=f"seed {seed}, tip {track}")
        a2.plot(tt, [float(r["length"]) * 1e3 for r in rr], "o-", color=col, ms=3)
    a1.set_ylabel("tip speed (m per unit load)" if qs else "tip speed (m/s)")
    a1.legend(fontsize=7, ncol=2)
    a2.set_ylabel("crack length from seed (mm)")
    a2.set_xlabel("load parameter t" if qs else "time (µs)")
    fig.savefig(prefix + "-speed.png", dpi=120, bbox_inches="tight")
    print(prefix + "-speed.png")


if __name__ == "__main__":
    main()
