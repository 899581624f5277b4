#!/usr/bin/env bash
# Setup time and peak memory per rank of a distributed run (issue 21 §3), for one deck run for
# two steps: on 1, 2 and 4 ranks (oversubscribed where the machine has fewer cores), one thread
# each. Usage: bench/mpi/setup.sh [DECK] [BUILD_DIR]   (default: the full ceramic tile, build/)
# Prints per rank count the run's setup_seconds (wall, run.json), each rank's CPU seconds and
# peak RSS (/usr/bin/time), the largest rank's peak RSS at the end of setup and the most nodes
# its setup held at once (run.json setup_peak_memory_bytes, setup_nodes_held; every node where
# the run has no setup_nodes_held), checks with `peridot post compare` that every rank count wrote what
# one process writes, then prints `peridot check --partition` for 2, 4 and 1024 ranks.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
deck=${1:-$root/examples/ceramic-tile/ceramic-tile.yaml}
build=${2:-$root/build}
peridot=$build/apps/peridot/peridot
out=$(mktemp -d /tmp/peridot-mpi-setup.XXXXXX)
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1
field() { /usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$1" "$2"; }
# Two steps: the run is its setup and two frames. The deck's relative paths stay valid.
short=$(dirname "$deck")/.setup-bench-$$.yaml
trap 'rm -f "$short"; rm -rf "$out"' EXIT
/usr/bin/python3 - "$deck" "$short" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
text, n = re.subn(r"final_time:\s*[0-9.eE+-]+", "final_time: 1.0e-7", text)
if n != 1:
    sys.exit("bench/mpi/setup.sh: the deck needs one solver.final_time to shorten")
open(sys.argv[2], "w").write(text)
PY
"$peridot" run "$short" -o "$out/serial" -q --threads 1
printf "%6s %10s %26s %28s %11s %11s\n" "ranks" "setup (s)" "CPU s per rank" "peak RSS MB per rank" \
  "setup MB" "nodes held"
for p in 1 2 4; do
  dir=$out/np$p
  # Each rank under /usr/bin/time, its figures in time.RANK.
  mpirun -n "$p" --bind-to none bash -c \
    '/usr/bin/time -o "$0.$OMPI_COMM_WORLD_RANK" -f "%U %M" "$@"' "$out/time" \
    "$peridot" run "$short" -o "$dir" -q --threads 1
  cpu="" rss=""
  for r in $(seq 0 $((p - 1))); do
    read -r u m < "$out/time.$r"
    cpu="$cpu $u"
    rss="$rss $((m * 1024 / 1000000))"  # %M is in KiB
  done
  held=$(field "$dir/run.json" setup_nodes_held 2> /dev/null || field "$dir/run.json" nodes)
  printf "%6s %10.2f %26s %28s %11d %11s\n" "$p" "$(field "$dir/run.json" setup_seconds)" "$cpu" "$rss" \
    "$(($(field "$dir/run.json" setup_peak_memory_bytes | cut -d. -f1) / 1000000))" "$held"
  "$peridot" post compare "$out/serial" "$dir" > /dev/null ||
    { echo "np $p differs from one process" >&2; exit 1; }
done
echo "every rank count wrote what one process writes (peridot post compare)"
"$peridot" check "$deck" --partition 2 --partition 4 --partition 1024 | sed -n '/decompositions/,$p'
