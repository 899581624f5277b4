#!/usr/bin/env bash
# Runs a deck on one process without mpirun, then under mpirun on 1..MAX ranks, and checks
# with `peridot post compare` that every rank count writes bitwise the same fields (matched by
# node id) and history. Usage: compare_ranks.sh PERIDOT MPIEXEC DECK OUT_DIR [MAX_RANKS]
# PERIDOT_TEST_MAX_RANKS, where set, lowers MAX_RANKS: .ci/run's sanitizer stage sets 3 (the
# Release stage before it has run every deck on 4). Mpi.SameAnswers.empty_ranks clears it: its
# ranks that own nothing are those past the third.
set -euo pipefail
peridot=$1
mpiexec=$2
deck=$3
out=$4
max=${5:-4}
if [ -n "${PERIDOT_TEST_MAX_RANKS:-}" ] && [ "$PERIDOT_TEST_MAX_RANKS" -lt "$max" ]; then
  max=$PERIDOT_TEST_MAX_RANKS
fi
# CI runs as root; this machine has 2 cores, so more ranks than cores.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1
rm -rf "$out"
mkdir -p "$out"
"$peridot" run "$deck" -o "$out/serial" -q --threads 2
for p in $(seq 1 "$max"); do
  threads=1
  [ "$p" -eq 2 ] && threads=2  # ranks and threads together
  "$mpiexec" -n "$p" "$peridot" run "$deck" -o "$out/np$p" -q --threads "$threads"
  grep -q "\"ranks\": $p" "$out/np$p/run.json"
  "$peridot" post compare "$out/serial" "$out/np$p"
  if [ -d "$out/serial/fragments" ]; then diff -r "$out/serial/fragments" "$out/np$p/fragments"; fi
  echo "np $p: identical to the one-process run"
done
