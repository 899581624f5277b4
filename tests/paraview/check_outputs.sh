#!/usr/bin/env bash
# ParaView opens Peridot's outputs: a serial run's fields.pvd (.vtu frames) and fields.e, and
# the same deck's 3-rank run (.pvtu frames, fields.e.3.0-2), checked array by array against
# Peridot's own reader by scripts/paraview_check.py under ParaView's pvpython (the Exodus files'
# global variables against history.csv), and a damage picture rendered by ParaView (offscreen,
# in xvfb-run's X server).
# usage: check_outputs.sh PERIDOT MPIEXEC PVPYTHON XVFB_RUN SOURCE_DIR OUT_DIR
set -euo pipefail
peridot=$1 mpiexec=$2 pvpython=$3 xvfb=$4 src=$5 out=$6
rm -rf "$out"
mkdir -p "$out"
deck=$src/tests/paraview/outputs.yaml
"$peridot" run "$deck" -o "$out/serial" -q
"$mpiexec" -n 3 "$peridot" run "$deck" -o "$out/ranks3" -q
ls "$out/ranks3/fields/"*.pvtu "$out/ranks3/fields.e.3."{0,1,2} >/dev/null  # one file per rank
"$xvfb" -a "$pvpython" "$src/scripts/paraview_check.py" --run "$out/serial" --run "$out/ranks3" \
  --exodus "$out/serial/fields.e" --like "$out/serial" \
  --exodus "$out/ranks3/fields.e.3.0" --like "$out/ranks3" \
  --render "$out/serial" --field damage -o "$out/damage.png"
# The picture is a PNG of the requested width.
/usr/bin/python3 - "$out/damage.png" <<'PY'
import struct, sys
data = open(sys.argv[1], "rb").read()
assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
w, h = struct.unpack(">II", data[16:24])
assert w == 1200 and 300 <= h <= 2400, (w, h)
print(f"damage.png: {w} x {h}, {len(data)} bytes")
PY
