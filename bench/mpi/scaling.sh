#!/usr/bin/env bash
# Strong scaling of a distributed run on this machine, and the decomposition figures of larger
# rank counts (weak-scaling estimate), for one deck.
# Usage: bench/mpi/scaling.sh [DECK] [BUILD_DIR]   (default: the reduced ceramic tile, build/)
# Prints, per configuration (ranks x threads), the loop time, bond updates per second and peak
# memory, checks that every configuration wrote the same history as 1 rank x 1 thread, then
# prints `peridot check --partition` for 2, 8, 64 and 512 ranks.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
deck=${1:-$root/examples/ceramic-tile/ceramic-tile-reduced.yaml}
build=${2:-$root/build}
peridot=$build/apps/peridot/peridot
out=$(mktemp -d /tmp/peridot-mpi-scaling.XXXXXX)
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
field() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$1" "$2"; }
printf "%-14s %10s %14s %12s\n" "ranks x thr" "loop (s)" "bond upd/s" "peak MB/rank"
for cfg in "1 1" "1 2" "2 1"; do
  set -- $cfg
  dir=$out/r$1t$2
  mpirun -n "$1" --bind-to none "$peridot" run "$deck" -o "$dir" -q --threads "$2"
  printf "%-14s %10.2f %14.4g %12.1f\n" "$1 x $2" "$(field "$dir/run.json" loop_seconds)" \
    "$(field "$dir/run.json" bond_updates_per_second)" \
    "$(python3 -c "print($(field "$dir/run.json" peak_memory_bytes) / 1e6)")"
  [ "$dir" = "$out/r1t1" ] || cmp -s "$out/r1t1/history.csv" "$dir/history.csv" ||
    { echo "history differs from 1 x 1: $dir" >&2; exit 1; }
done
echo "all configurations wrote the same history (bitwise)"
"$peridot" check "$deck" --partition 2 --partition 8 --partition 64 --partition 512 |
  sed -n '/decompositions/,$p'
rm -rf "$out"
