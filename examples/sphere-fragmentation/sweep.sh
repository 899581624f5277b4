#!/usr/bin/env bash
# The rate sweep of the expanding sphere: sphere.yaml (or, with DECK=cell.yaml, the periodic
# cell) at each strain rate and spacing, each run measured by `peridot post fragments`, one line
# per run in OUT/sweep.csv.
# Usage: [DECK=cell.yaml] examples/sphere-fragmentation/sweep.sh PERIDOT OUT [RATES] [SPACINGS]
#   RATES default "50 100 250 500 1000 5000" (1/s), SPACINGS default "3.0e-3 2.0e-3" (m).
#   DECK=sphere-glass.yaml G0=3.8 RHO=2440: the soda-lime glass sphere (G0 and RHO give the
#   Grady size: the deck's fracture energy and density; the alumina's by default).
set -euo pipefail
peridot=${1:?usage: sweep.sh PERIDOT OUT [RATES] [SPACINGS]}
out=${2:?usage: sweep.sh PERIDOT OUT [RATES] [SPACINGS]}
rates=${3:-50 100 250 500 1000 5000}
spacings=${4:-3.0e-3 2.0e-3}
here=$(cd "$(dirname "$0")" && pwd)
deck=${DECK:-sphere.yaml}
g0=${G0:-53.5}
rho=${RHO:-3900}
mkdir -p "$out"
echo "strain_rate,spacing,nodes,fragments,counted,dust_fraction,largest_fraction,mean_diameter,median_diameter,grady_size,wall_seconds" > "$out/sweep.csv"
for dx in $spacings; do
  for rate in $rates; do
    run="$out/rate${rate}_dx${dx}"
    sed -e "s/\"250\*x\", \"250\*y\", \"250\*z\"/\"$rate*x\", \"$rate*y\", \"$rate*z\"/" \
        -e "s/strain_rate: 250/strain_rate: $rate/" \
        -e "s/spacing: 2.0e-3/spacing: $dx/" -e "s#directory: out/[a-z-]*#directory: $run#" \
        "$here/$deck" > "$out/rate${rate}_dx${dx}.yaml"
    grep -q "\"$rate\*x\"" "$out/rate${rate}_dx${dx}.yaml"
    if grep -q "strain_rate:" "$here/$deck"; then grep -q "strain_rate: $rate}" "$out/rate${rate}_dx${dx}.yaml"; fi
    "$peridot" run "$out/rate${rate}_dx${dx}.yaml" -q
    "$peridot" post fragments "$run" --strain-rate "$rate" --fracture-energy "$g0" --density "$rho" --min-nodes 4 > /dev/null
    python3 - "$run" "$rate" "$dx" >> "$out/sweep.csv" <<'PY'
import glob, json, sys
run, rate, dx = sys.argv[1:]
s = json.load(open(sorted(glob.glob(run + "/fragment_stats/summary_step_*.json"))[-1]))
r = json.load(open(run + "/run.json"))
total = s["fragment_mass"] + s["dust_mass"]
largest = 0.0
import csv
rows = list(csv.DictReader(open(s["table"])))
if rows:
    largest = float(rows[0]["mass"]) / total
print(f"{rate},{dx},{r['nodes']},{s['fragments']},{s['counted']},{s['dust_mass'] / total:.4f},"
      f"{largest:.4f},{s['mean_diameter']:.4g},{s['median_diameter']:.4g},{s['grady_size']:.4g},"
      f"{r['wall_seconds']:.1f}")
PY
  done
done
cat "$out/sweep.csv"
