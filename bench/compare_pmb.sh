#!/usr/bin/env bash
# Before/after comparison of two bench_pmb binaries on a noisy machine: runs them alternately,
# ROUNDS times (each run: REPS repetitions, one process per model size), and prints per
# benchmark the median rate of each binary and the median of the per-round ratios new/old
# (paired, so that slow drifts of the machine's speed cancel), with the ratios' range.
#   bench/compare_pmb.sh OLD/bench_pmb NEW/bench_pmb            # ROUNDS=6 REPS=3
set -euo pipefail
old="$1" new="$2"
rounds="${ROUNDS:-6}" reps="${REPS:-3}"
filter="${FILTER:-pmb_forces|pmb_forces_energy|explicit_step}"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
for r in $(seq "$rounds"); do
  for size in 1M 20M; do
    for which in old new; do
      bin="$old"; [[ $which == new ]] && bin="$new"
      "$bin" --benchmark_filter="^(${filter})/${size}/" --benchmark_repetitions="$reps" \
        --benchmark_format=json 2>/dev/null >"$out/$which.$size.$r.json"
    done
  done
  echo "round $r/$rounds done, load average $(cut -d' ' -f1-3 /proc/loadavg)" >&2
done
python3 - "$out" "$rounds" <<'PY'
import glob, json, statistics, sys
out, rounds = sys.argv[1], int(sys.argv[2])
def medians(path):  # benchmark -> median bond updates/s over the repetitions of one run
    runs = {}
    for b in json.load(open(path))["benchmarks"]:
        if b.get("run_type") == "iteration":
            runs.setdefault(b["run_name"].removesuffix("/real_time"), []).append(b["bond_updates"])
    return {k: statistics.median(v) for k, v in runs.items()}
rows = {}
for r in range(1, rounds + 1):
    for size in ("1M", "20M"):
        a, b = medians(f"{out}/old.{size}.{r}.json"), medians(f"{out}/new.{size}.{r}.json")
        for k in a:
            rows.setdefault(k, []).append((a[k], b[k]))
print(f"{'benchmark':32} {'old bond upd/s':>15} {'new bond upd/s':>15} {'new/old':>8} {'range':>13}")
for k, v in rows.items():
    ratios = sorted(n / o for o, n in v)
    print(f"{k:32} {statistics.median(o for o, _ in v):15.3e} {statistics.median(n for _, n in v):15.3e} "
          f"{statistics.median(ratios):8.2f} {ratios[0]:6.2f}-{ratios[-1]:<6.2f}")
print(f"medians over {rounds} alternating rounds (each the median of its repetitions)")
PY
