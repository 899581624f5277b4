#!/usr/bin/env bash
# Striking velocities through perforation.yaml: one run each, and one line per run in
# OUT/sweep.csv (striking and residual velocity, the peak deceleration and the nose tip's depth
# at that peak, the wall time).
# Usage: examples/concrete-perforation/sweep.sh PERIDOT OUT [VELOCITIES]  (default "300 500 750 1000" m/s)
set -euo pipefail
peridot=${1:?usage: sweep.sh PERIDOT OUT [VELOCITIES]}
out=${2:?usage: sweep.sh PERIDOT OUT [VELOCITIES]}
speeds=${3:-300 500 750 1000}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
echo "striking,residual,peak_deceleration_g,tip_depth_at_peak_mm,wall_seconds" > "$out/sweep.csv"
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
run, v = sys.argv[1], float(sys.argv[2])
rows = list(csv.DictReader(open(run + "/history.csv")))
z0 = float(rows[0]["projectile_com_position_z"])
peak = max(rows, key=lambda r: float(r["projectile_com_acceleration_z"]))
depth = (0.203 - (float(peak["projectile_com_position_z"]) - z0 + 0.203)) * 1e3
wall = json.load(open(run + "/run.json"))["wall_seconds"]
print(f"{v:.0f},{-float(rows[-1]['projectile_com_velocity_z']):.1f},"
      f"{float(peak['projectile_com_acceleration_z']) / 9.81:.4g},{depth - 25:.1f},{wall:.0f}")
PY
done
cat "$out/sweep.csv"
