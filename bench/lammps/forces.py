#!/usr/bin/python3
"""What LAMMPS's peri/lps, peri/ves and peri/eps compute, force by force.

Runs LAMMPS on one of compare.py's smooth cases (the examples/peri cylinder with the initial
velocity field) for a few steps with a dump of positions and forces every step, then recomputes
every dumped force density from the dumped positions with numpy, twice:

- "LAMMPS's formula": the pair style's force as its source writes it (src/PERI/pair_peri_*.cpp:
  omega = 1/|xi|, the edge ramp, its dilatation and weighted volume; for ves the back
  extensions replayed step by step from the positions, as LAMMPS advances them at each force
  evaluation; for eps the elastic force, checked to apply by recomputing its yield test);
- "Peridigm's formula": the same quantities in the form Peridot (and Peridigm) use, t_i<xi> +
  t_j<-xi> with each end's deviatoric extension e - theta zeta/3 taken with that end's
  dilatation (lps: (3K - 5G) theta/m omega zeta + 15G/m omega e, which is the same as LAMMPS's).

It prints, per step, max |f_LAMMPS - f| over the nodes relative to max |f_LAMMPS| for both. The
first tells whether the formula read from the source is what the binary computes (to
round-off); the second how far LAMMPS's force is from the reference model on the same
positions, and where (surface or bulk nodes).

Usage: forces.py --model lps|ves|ves0|eps [--steps N] [--work DIR]
"""
import argparse
import math
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

import compare as c

HERE = Path(__file__).resolve().parent


def bonds_of(x0):
    """Directed bonds (i, j) within the horizon, and the index of each bond's reverse."""
    n = len(x0)
    ii, jj = [], []
    for a in range(0, n, 512):
        d = x0[a:a + 512, None, :] - x0[None, :, :]
        r2 = np.einsum("ijk,ijk->ij", d, d)
        i, j = np.nonzero(r2 <= c.DELTA * c.DELTA)
        keep = (i + a) != j
        ii.append(i[keep] + a)
        jj.append(j[keep])
    i, j = np.concatenate(ii), np.concatenate(jj)
    key = i * n + j
    order = np.argsort(key)
    i, j, key = i[order], j[order], key[order]
    rev = np.searchsorted(key, j * n + i)
    return i, j, rev


class Bonds:
    def __init__(self, x0):
        self.n = len(x0)
        self.i, self.j, self.rev = bonds_of(x0)
        self.r0 = np.linalg.norm(x0[self.j] - x0[self.i], axis=1)
        half = 0.5 * c.LC
        self.vfs = np.where(np.abs(self.r0 - c.DELTA) <= half,
                            (-1.0 / c.LC) * self.r0 + (1.0 + (c.DELTA - half) / c.LC), 1.0)
        self.om = 1.0 / self.r0
        self.m = self.sum(self.om * self.r0 * self.r0 * c.VOL * self.vfs)

    def sum(self, w):
        return np.bincount(self.i, w, self.n)

    def geometry(self, x):
        y = x[self.j] - x[self.i]
        r = np.linalg.norm(y, axis=1)
        dr = r - self.r0
        theta = 3.0 / self.m * self.sum(self.om * self.r0 * dr * c.VOL * self.vfs)
        return y, r, dr, theta

    def force(self, rk, y, r):
        """f_i = sum_j rk/r (x_j - x_i): LAMMPS's fbond = -rk/r times (x_i - x_j)."""
        h = rk / r
        return np.stack([self.sum(h * y[:, k]) for k in range(3)], 1)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--model", choices=["lps", "ves", "ves0", "eps"], default="ves")
    ap.add_argument("--steps", type=int, default=40)
    ap.add_argument("--radius-cells", type=int, default=16)
    ap.add_argument("--height-cells", type=int, default=10)
    ap.add_argument("--work", default=None)
    a = ap.parse_args()
    variant = {"lps": "lps", "ves": "ves", "ves0": "ves0", "eps": "eps"}[a.model]
    work = Path(a.work or f"/tmp/lammps-forces-{a.model}")
    if work.exists():
        shutil.rmtree(work)
    work.mkdir(parents=True)
    radius, height = a.radius_cells * c.LC, a.height_cells * c.LC
    deck = c.lammps_field_input(variant, radius, height, a.steps)
    deck = deck.replace("dump            1 all custom 100 dump.peri id x y z c_1",
                        "dump            1 all custom 1 dump.peri id x y z fx fy fz")
    (work / "in.peri").write_text(deck)
    p = subprocess.run(["lmp", "-in", "in.peri", "-log", "log.lammps", "-screen", "none"],
                       cwd=work, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"lmp failed:\n{p.stdout[-2000:]}\n{p.stderr[-2000:]}")
    frames = c.read_dump(work / "dump.peri")
    x0 = frames[0][:, 1:4]
    b = Bonds(x0)
    i, j = b.i, b.j
    K, G, V = c.LPS_K, c.LPS_G, c.VOL
    lam = {"ves": c.VES_LAMBDA, "ves0": 0.0}.get(a.model, 0.0)
    c1 = c.VES_TAU / c.DT
    decay = math.exp(-1.0 / c1)
    beta = 1.0 - c1 * (1.0 - decay)
    nb = len(i)
    # LAMMPS's per-bond history (at the bond's owner i, with theta_i), and Peridigm's, which is
    # the same recurrence per directed bond; Peridigm's force also reads the reverse bond's.
    ed_prev = np.zeros(nb)
    eb = np.zeros(nb)
    limit = math.sqrt(2.0 * 25.0 / 8.0 / math.pi / c.DELTA**5 * c.EPS_YIELD**2)
    surface = b.sum(np.ones(nb)) < b.sum(np.ones(nb)).max() - 0.5  # nodes with a cut family
    print(f"{a.model}: {b.n} nodes, {nb} directed bonds, {a.steps} steps; relative to max |f| "
          f"of LAMMPS at each step; Peridigm's formula with LAMMPS's omega = 1/|xi|")
    print(f"{'step':>5s} {'LAMMPS formula':>15s} {'Peridigm formula':>17s} "
          f"{'  bulk nodes':>12s} {'eps yield test':>15s}")
    worst = [0.0, 0.0, 0.0]
    for s in range(1, a.steps + 1):
        x, fl = frames[s][:, 1:4], frames[s][:, 4:7]
        y, r, dr, th = b.geometry(x)
        wv = V * b.vfs
        pres = b.om * (th[i] / b.m[i] + th[j] / b.m[j]) * b.r0  # omega (theta_i/m_i + theta_j/m_j) zeta
        both = b.om * (1.0 / b.m[i] + 1.0 / b.m[j])
        ed = dr - th[i] * b.r0 / 3.0  # LAMMPS: theta_i at both ends
        ed_j = dr - th[j] * b.r0 / 3.0
        yield_ratio = float("nan")
        if a.model == "lps":
            rk = (3 * K - 5 * G) * wv * pres + 15 * G * wv * both * dr
            rk_ref = rk
        else:
            eb_new = ed_prev * (1 - decay) + eb * decay + beta * (ed - ed_prev)
            rk = 3 * K * wv * pres
            rk = rk + ((1 - lam) * 15.0) * (G * wv) * both * ed
            rk = rk + (lam * 15.0) * (G * wv) * both * (ed - eb_new)
            # Peridigm: each end's deviatoric state with its own dilatation and back extension
            # (the reverse bond's entry is j's own history, advanced with theta_j).
            ti = (3 * K * th[i] / b.m[i]) * b.om * b.r0 + (15 * G / b.m[i]) * b.om * (
                (1 - lam) * ed + lam * (ed - eb_new))
            eb_new_j = eb_new[b.rev]
            tj = (3 * K * th[j] / b.m[j]) * b.om * b.r0 + (15 * G / b.m[j]) * b.om * (
                (1 - lam) * ed_j + lam * (ed_j - eb_new_j))
            rk_ref = (ti + tj) * wv
            ed_prev, eb = ed, eb_new
            if a.model == "eps":
                t = 15 * G * (b.om * th[i] / b.m[i] + b.om * th[j] / b.m[j]) * ed
                yield_ratio = (np.sqrt(b.sum(t * t * wv)) / limit).max()
        f = b.force(rk, y, r)
        f_ref = b.force(rk_ref, y, r)
        scale = np.linalg.norm(fl, axis=1).max()
        e1 = np.linalg.norm(f - fl, axis=1).max() / scale
        d2 = np.linalg.norm(f_ref - fl, axis=1)
        e2, e3 = d2.max() / scale, d2[~surface].max() / scale
        worst = [max(worst[0], e1), max(worst[1], e2), max(worst[2], e3)]
        if s <= 5 or s % 10 == 0:
            print(f"{s:5d} {e1:15.2e} {e2:17.2e} {e3:12.2e} {yield_ratio:15.3g}")
    print(f"largest over the steps: LAMMPS formula {worst[0]:.2e}, Peridigm formula {worst[1]:.2e} "
          f"(nodes with a full family: {worst[2]:.2e}); {int(surface.sum())} of {b.n} nodes have a "
          f"cut family")


if __name__ == "__main__":
    main()
