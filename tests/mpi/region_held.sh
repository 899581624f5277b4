#!/usr/bin/env bash
# A lattice deck on RANKS ranks: the run's setup_nodes_held (run.json: the most nodes the
# largest rank's setup held at once) must be below FRACTION of the model's nodes, i.e. no rank
# generated or received every node; and the run writes what one process writes.
# Usage: region_held.sh PERIDOT MPIEXEC DECK OUT_DIR RANKS FRACTION
set -euo pipefail
peridot=$1
mpiexec=$2
deck=$3
out=$4
ranks=$5
fraction=$6
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1
rm -rf "$out"
mkdir -p "$out"
"$peridot" run "$deck" -o "$out/serial" -q --threads 1
"$mpiexec" -n "$ranks" "$peridot" run "$deck" -o "$out/np$ranks" -q --threads 1
"$peridot" post compare "$out/serial" "$out/np$ranks"
/usr/bin/python3 - "$out/np$ranks/run.json" "$fraction" <<'PY'
import json, sys
run = json.load(open(sys.argv[1]))
held, nodes = run["setup_nodes_held"], run["nodes"]
print(f"setup_nodes_held {held} of {nodes} nodes ({held / nodes:.3f})")
if not held < float(sys.argv[2]) * nodes:
    sys.exit(f"a rank's setup held {held} of the {nodes} nodes: more than {sys.argv[2]} of them")
PY
