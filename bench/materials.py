#!/usr/bin/python3
"""The material models side by side: bench_materials in rounds, ratios within each round.

Each round is one run of bench_materials (every model once, one after the other, on the same
22^3 cube). The machine's speed drifts over minutes and other jobs share it, so the figure to
read is the median over rounds of the ratio within a round (model time / LPS time, and / PMB
time), next to the medians of the rates. Prints a table and writes the raw rounds as JSON.

Usage: bench/materials.py [--bench PATH] [--rounds N] [--threads 1|2] [--min-time S]
                          [--json OUT]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
MODELS = ["pmb", "lps", "elastic_plastic", "viscoelastic", "pmb_plastic", "pmb_viscous"]


def one_round(bench, threads, min_time):
    p = subprocess.run([bench, f"--benchmark_filter=/threads:{threads}/",
                        f"--benchmark_min_time={min_time}", "--benchmark_format=json"],
                       capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"{bench} failed ({p.returncode}):\n{p.stderr[-3000:]}")
    out = {}
    for b in json.loads(p.stdout)["benchmarks"]:
        if b.get("error_occurred"):
            sys.exit(f"{b['name']}: {b.get('error_message')}")
        out[b["name"].split("/")[0]] = b
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bench", default=str(HERE.parent / "build/bench/bench_materials"))
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--min-time", type=float, default=1.0)
    ap.add_argument("--json", default=None)
    a = ap.parse_args()
    env_load = []
    rounds = []
    for r in range(a.rounds):
        load = open("/proc/loadavg").read().split()[0]
        rounds.append(one_round(a.bench, a.threads, a.min_time))
        env_load.append(load)
        t = rounds[-1]
        print(f"round {r + 1} (load {load}): " + ", ".join(
            f"{m} {t[m]['real_time']:.1f} ms" for m in MODELS if m in t), flush=True)
    print(f"\n{a.rounds} rounds, {a.threads} thread(s), loads at the start of each round: "
          f"{', '.join(env_load)}")
    first = rounds[0]
    print(f"{'model':16s} {'time (ms)':>10s} {'bond upd/s':>11s} {'/ LPS':>6s} {'/ PMB':>6s} "
          f"{'per round / LPS':>28s} {'B/bond':>7s} {'state':>6s} {'yielded':>8s}")
    summary = {}
    for m in MODELS:
        times = [rd[m]["real_time"] for rd in rounds]
        rate = statistics.median(rd[m]["bond_updates"] for rd in rounds)
        vs_lps = [rd[m]["real_time"] / rd["lps"]["real_time"] for rd in rounds]
        vs_pmb = [rd[m]["real_time"] / rd["pmb"]["real_time"] for rd in rounds]
        b = first[m]
        summary[m] = dict(time_ms=statistics.median(times), bond_updates=rate,
                          over_lps=statistics.median(vs_lps), over_pmb=statistics.median(vs_pmb),
                          over_lps_rounds=vs_lps, model_B_per_bond=b["model_B_per_bond"],
                          state_B_per_bond=b["state_B_per_bond"], yielded=b["yielded"])
        print(f"{m:16s} {statistics.median(times):10.2f} {rate:11.3e} "
              f"{statistics.median(vs_lps):6.2f} {statistics.median(vs_pmb):6.2f} "
              f"{', '.join(f'{x:.2f}' for x in vs_lps):>28s} {b['model_B_per_bond']:7.2f} "
              f"{b['state_B_per_bond']:6.2f} {b['yielded']:8.2f}")
    print("time: median of the rounds; / LPS, / PMB: median of the per-round ratios of the times; "
          "B/bond: Model::memory_bytes() per directed bond (state: the models' internal state)")
    if a.json:
        Path(a.json).write_text(json.dumps(dict(rounds=rounds, summary=summary, loads=env_load),
                                           indent=1))


if __name__ == "__main__":
    main()
