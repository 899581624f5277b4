#!/usr/bin/env bash
# An error met on one rank only ends every rank, with one message and one exit status, and
# never hangs (each run has a time limit). Usage: one_rank_fails.sh PERIDOT MPIEXEC DECK OUT_DIR
#  1. Rank 1 alone cannot write its second frame piece (the write-failure injection, on rank 1
#     only): the frame's collective shares rank 1's error, every rank ends with exit status 1,
#     rank 0 prints the one message, and run.json says "failed".
#  2. A body force that turns NaN on some nodes only: the ranks that own them meet the input
#     error mid-step and abort the group with exit status 2.
set -uo pipefail
peridot=$1
mpiexec=$2
deck=$3
out=$4
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1 OMP_NUM_THREADS=1
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$out"
mkdir -p "$out"
timeout 120 "$mpiexec" -n 3 "$peridot" run "$deck" -o "$out/clean" -q -t 1 || fail "clean run"
piece=$(stat -c %s "$out/clean/fields/step_00000000_p0001.vtu")
budget=$((piece * 3 / 2))
PERIDOT_FAIL_WRITE_AFTER=$budget PERIDOT_FAIL_WRITE_RANK=1 timeout 120 \
  "$mpiexec" -n 3 "$peridot" run "$deck" -o "$out/write" -q -t 1 2> "$out/write.err"
status=$?
cat "$out/write.err"
[ "$status" -eq 1 ] || fail "write failure on rank 1: exit status $status, expected 1"
[ "$(grep -c 'peridot: error:' "$out/write.err")" -eq 1 ] || fail "expected one message"
grep -q "peridot: error: rank 1: writing '.*_p0001.vtu.tmp' failed: No space left on device" \
  "$out/write.err" || fail "the message names rank 1's file"
grep -q '"status": "failed"' "$out/write/run.json" || fail "run.json says failed"
[ -f "$out/write/fields/step_00000000.pvtu" ] || fail "frame 0 kept"
echo "write failure on rank 1: every rank ended, exit status 1, one message"

sed 's|^initial_conditions:|boundary_conditions:\n  - {block: plate, body_force: {x: "t > 2.5e-8 \&\& x > 0.0085 ? 0/0 : 0"}}\ninitial_conditions:|' \
  "$deck" > "$out/nan.yaml"
timeout 120 "$mpiexec" -n 3 "$peridot" run "$out/nan.yaml" -o "$out/nan" -q -t 1 2> "$out/nan.err"
status=$?
cat "$out/nan.err"
[ "$status" -eq 2 ] || fail "NaN on some ranks: exit status $status, expected 2"
grep -q "gives NaN at step 3" "$out/nan.err" || fail "the message names the step"
echo "NaN body force on some ranks: every rank ended, exit status 2"
