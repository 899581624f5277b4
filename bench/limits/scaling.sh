#!/usr/bin/env bash
# Time per explicit PMB step against problem size, 1e5 to 1e8 bonds (bench_pmb's
# explicit_step on cubes of CELLS^3 nodes, each size in its own process so that its peak RSS
# is its own), then the table and plot (scaling.csv, docs/scaling.png).
# Usage: bench/limits/scaling.sh [BUILD_DIR=build] [THREADS="1 2"] [CELLS="10 15 22 32 47 70 96"]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${1:-$root/build}
threads=${THREADS:-1 2}
cells=${CELLS:-10 15 22 32 47 70 96}
out=${OUT:-$here/scaling.csv}
echo "cells,threads,bonds,ms_per_step,bond_updates_per_s,peak_rss_B_per_bond,model_B_per_bond,load" >"$out"
for c in $cells; do
  for t in $threads; do
    json=$(mktemp)
    BENCH_PMB_CELLS=$c OMP_NUM_THREADS=$t "$build/bench/bench_pmb" \
      --benchmark_filter="^explicit_step/cells$c/threads:$t/" --benchmark_repetitions=3 \
      --benchmark_report_aggregates_only=true --benchmark_format=json >"$json" 2>/dev/null
    load=$(cut -d' ' -f1 /proc/loadavg)
    /usr/bin/python3 - "$c" "$t" "$load" "$json" >>"$out" <<'PY'
import json, sys
c, t, load, path = sys.argv[1:]
d = json.load(open(path))
med = [b for b in d["benchmarks"] if b.get("aggregate_name") == "median"][0]
print(f"{c},{t},{med['bonds']:.0f},{med['real_time']:.6g},{med['bond_updates']:.4g},"
      f"{med['peak_rss_B_per_bond']:.4g},{med['model_B_per_bond']:.4g},{load}")
PY
    rm -f "$json"
    tail -1 "$out"
  done
done
/usr/bin/python3 "$here/scaling_plot.py" "$out" "$root/docs/scaling.png"
