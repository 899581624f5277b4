#!/usr/bin/env bash
# A run continued from its checkpoint on another number of ranks writes the same fields
# (matched by node id) and history as the uninterrupted one-process run, bitwise: a checkpoint
# written by one process continued on 3 ranks, and one written by 2 ranks continued by one
# process. Usage: restart_ranks.sh PERIDOT MPIEXEC DECK OUT_DIR CHECKPOINT_EVERY
set -euo pipefail
peridot=$1
mpiexec=$2
deck=$3
out=$4
every=$5
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1
rm -rf "$out"
mkdir -p "$out"
# The deck with checkpoints (its output section is a one-line flow map).
sed "s/^output: {/output: {checkpoint: {every: $every, keep: 50}, /" "$deck" > "$out/ck.yaml"
grep -q "checkpoint: {every: $every" "$out/ck.yaml"
"$peridot" run "$deck" -o "$out/ref" -q --threads 2
second() { ls "$1/checkpoints" | sort | sed -n 2p; }

"$peridot" run "$out/ck.yaml" -o "$out/one" -q --threads 1
ck=$(second "$out/one")
"$mpiexec" -n 3 "$peridot" run "$out/ck.yaml" --restart "$out/one/checkpoints/$ck" -o "$out/one" \
  -q --threads 1
grep -q '"ranks": 3' "$out/one/run.json"
"$peridot" post compare "$out/ref" "$out/one"
echo "1 -> 3 ranks from $ck: identical to the uninterrupted run"

"$mpiexec" -n 2 "$peridot" run "$out/ck.yaml" -o "$out/two" -q --threads 1
ck=$(second "$out/two")
"$peridot" run "$out/ck.yaml" --restart "$out/two/checkpoints/$ck" -o "$out/two" -q --threads 2
grep -q '"ranks": 1' "$out/two/run.json"
"$peridot" post compare "$out/ref" "$out/two"
echo "2 -> 1 ranks from $ck: identical to the uninterrupted run"
