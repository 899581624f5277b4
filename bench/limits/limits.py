#!/usr/bin/python3
"""This machine's two limits on PMB and LPS bond updates, memory bandwidth and the divide unit,
and the fraction of each that Peridot's kernels reach (docs/performance.md, "Against the
machine's limit").

Runs stream_triad (1 and 2 threads), sqrt_div (the square roots and divisions of a bond update),
bench_pmb's pmb_forces on 56^3 nodes (2.0e7 bonds) and
bench_lps (pmb_forces and lps_forces, BENCH_LPS_CELLS=56), medians of repetitions, and prints
the bytes per bond update of each kernel (the derivation is in docs/performance.md), the bound
bandwidth / bytes, the sqrt/div bound, and the achieved fractions.
Usage: limits.py [BUILD_DIR=build] [--reps N]"""
import json
import os
import re
import subprocess
import sys
from pathlib import Path

root = Path(__file__).resolve().parents[2]
args = [a for a in sys.argv[1:] if not a.startswith("--")]
build = Path(args[0]) if args else root / "build"
reps = 5
for a in sys.argv[1:]:
    if a.startswith("--reps="):
        reps = int(a.split("=")[1])
CELLS = 56


def loadavg():
    return open("/proc/loadavg").read().split()[0]


def bench(exe, flt, env):
    out = subprocess.run([str(build / "bench" / exe), f"--benchmark_filter={flt}",
                          f"--benchmark_repetitions={reps}", "--benchmark_report_aggregates_only=true",
                          "--benchmark_format=json"], env=dict(os.environ, **env),
                         capture_output=True, text=True, check=True).stdout
    res = {}
    for b in json.loads(out)["benchmarks"]:
        if b.get("aggregate_name") == "median" or (reps == 1 and b["run_type"] == "iteration"):
            res[b["run_name"]] = b
    return res


print(f"load before: {open('/proc/loadavg').read().strip()}")
tri = subprocess.run([str(build / "bench" / "stream_triad"), "1024", "20", "1", "2"],
                     capture_output=True, text=True, check=True).stdout
print(tri.strip())
bw = {int(t): float(med) for t, med in re.findall(r"threads (\d+): best \S+ GB/s, median (\S+)", tri)}
print(f"load after triad: {loadavg()}")
# The divide unit's limit: the square roots and divisions of a PMB and an LPS bond update, on
# independent lanes held in registers.
sd = subprocess.run([str(build / "bench" / "sqrt_div"), "200", "7", "1", "2"],
                    capture_output=True, text=True, check=True).stdout
print(sd.strip())
div = {(k, int(t)): float(med) for k, t, med in
       re.findall(r"(\w+) \(.*?\) threads (\d+): best \S+ chains/s, median (\S+)", sd)}
print(f"load after sqrt_div: {loadavg()}")

pmb = bench("bench_pmb", f"^pmb_forces/cells{CELLS}/", {"BENCH_PMB_CELLS": str(CELLS)})
print(f"load after bench_pmb: {loadavg()}")
lps = bench("bench_lps", "", {"BENCH_LPS_CELLS": str(CELLS)})
print(f"load after bench_lps: {loadavg()}")

any_b = next(iter(pmb.values()))
bonds = any_b["bonds"]
nodes = CELLS**3
bpn = bonds / nodes
# Bytes each kernel must move per directed bond (minimum traffic: streamed per-bond arrays
# once, per-node arrays once per pass; the neighbours' rows are gathered from cache, since along
# the Morton order consecutive families overlap). The AVX-512 PMB kernels first pack x, u, V
# (and s0) into PmbMaterial's rows (PmbRows), 64 bytes per node written, then read those rows.
pmb_node = (8 + 24 + 24 + 8       # offset, x, u, V read (to pack, and node i's own)
            + 64 + 64 + 64        # pmb_rows written + write-allocate, read by the bond loop
            + 16 + 48)            # dissipated r+w, f write + write-allocate
pmb_bytes = 5 + pmb_node / bpn
lps_node = (8 + 24 + 24 + 8 + 32 + 32) + (8 + 24 + 24 + 32 + 16 + 48)  # pass 1, pass 2
lps_bytes = 2 * 5 + lps_node / bpn
print(f"\n{nodes} nodes, {bonds:.4g} directed bonds, {bpn:.1f} bonds per node")
print(f"bytes per bond update: PMB {pmb_bytes:.2f} (5 streamed + {pmb_node} B/node), "
      f"LPS {lps_bytes:.2f} (2 x 5 streamed + {lps_node} B/node)")
print(f"{'kernel':8s} {'threads':>7s} {'triad GB/s':>10s} {'bound /s':>10s} {'achieved /s':>11s} "
      f"{'fraction':>8s} {'sqrt/div bound':>14s} {'fraction':>8s}  (source)")
rows = []
for kernel, bytes_, src, table, pat in [
        ("PMB", pmb_bytes, "bench_pmb pmb_forces", pmb, "pmb_forces/cells{c}/threads:{t}/real_time"),
        ("PMB", pmb_bytes, "bench_lps pmb_forces", lps, "pmb_forces/cells{c}/threads:{t}/real_time"),
        ("LPS", lps_bytes, "bench_lps lps_forces", lps, "lps_forces/cells{c}/threads:{t}/real_time")]:
    for t in (1, 2):
        name = pat.format(c=CELLS, t=t)
        if name not in table:
            continue
        b = table[name]
        rate = b["bonds"] / (b["real_time"] * 1e-3) if "bond_updates" not in b else b["bond_updates"]
        bound = bw[t] * 1e9 / bytes_
        dbound = div[(kernel.lower(), t)]
        rows.append((kernel, t, bw[t], bound, rate, rate / bound, src))
        print(f"{kernel:8s} {t:7d} {bw[t]:10.2f} {bound:10.3g} {rate:11.3g} {rate / bound:8.1%} "
              f"{dbound:14.3g} {rate / dbound:8.1%}  ({src})")
