#!/usr/bin/env bash
# Striking velocities through perforation.yaml: one run each, and one line per run in
# OUT/sweep.csv (striking velocity, residual velocity at the end and the lowest on the way, the
# peak of the smoothed deceleration and the nose tip's depth at it, the wall time).
# Usage: examples/concrete-perforation/sweep.sh PERIDOT OUT [VELOCITIES]  (default "300 500 750 1000" m/s)
set -euo pipefail
peridot=${1:?usage: sweep.sh PERIDOT OUT [VELOCITIES]}
out=${2:?usage: sweep.sh PERIDOT OUT [VELOCITIES]}
speeds=${3:-300 500 750 1000}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
echo "striking,residual,lowest,peak_deceleration_g,tip_depth_at_peak_mm,wall_seconds" > "$out/sweep.csv"
for v in $speeds; do
  run="$out/v$v"
  # Long enough for the tail to leave the slab at the striking speed (0.45 m), at most 1.6 ms.
  t=$(python3 -c "print(f'{min(1.6e-3, 0.45 / $v):.3e}')")
  sed -e "s/velocity: \[0, 0, -500\]/velocity: [0, 0, -$v]/" -e "s/final_time: 1.0e-3/final_time: $t/" \
      -e "s#directory: out/concrete-perforation#directory: $run#" "$here/perforation.yaml" > "$out/v$v.yaml"
  grep -q -- "-$v\]" "$out/v$v.yaml"
  "$peridot" run "$out/v$v.yaml" -q
  python3 - "$run" "$v" >> "$out/sweep.csv" <<'PY'
import csv, json, sys
run, v0 = sys.argv[1], float(sys.argv[2])
rows = list(csv.DictReader(open(run + "/history.csv")))
z0 = float(rows[0]["projectile_com_position_z"])
t = [float(r["time"]) for r in rows]
v = [-float(r["projectile_com_velocity_z"]) for r in rows]
# -dv/dt by central differences over about 12 mm of travel on either side (as plot.py).
k = max(1, round(0.012 / (v0 * (t[1] - t[0]))))
peak, at = 0.0, 0
for i in range(len(v)):
    a, b = max(i - k, 0), min(i + k, len(v) - 1)
    g = (v[a] - v[b]) / (t[b] - t[a]) / 9.81
    if g > peak:
        peak, at = g, i
depth = (z0 - float(rows[at]["projectile_com_position_z"]) - 0.025) * 1e3
wall = json.load(open(run + "/run.json"))["wall_seconds"]
print(f"{v0:.0f},{v[-1]:.1f},{min(v):.1f},{peak:.4g},{depth:.1f},{wall:.0f}")
PY
done
cat "$out/sweep.csv"
