#!/usr/bin/env bash
# A node-file deck on RANKS ranks (problem/region.hpp: each rank reads its part of the file's
# lines): as region_held.sh, no rank's setup holds FRACTION of the nodes, and the run writes
# what one process writes. The node file is pmb_precrack.yaml's plate, jittered.
# Usage: node_file_held.sh PERIDOT MPIEXEC OUT_DIR RANKS FRACTION
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
out=$3
rm -rf "$out"
mkdir -p "$out"
/usr/bin/python3 - "$out/plate.nodes" <<'PY'
import random, sys
rng = random.Random(5)
dx = 1.0e-3
with open(sys.argv[1], "w") as f:
    f.write("# x y z block volume: a jittered 40 x 20 x 4 plate\n")
    for k in range(4):
        for j in range(20):
            for i in range(40):
                p = [(c + 0.5 + 0.2 * (rng.random() - 0.5)) * dx for c in (i, j, k)]
                f.write(f"{p[0]!r} {p[1]!r} {p[2]!r} 1 {dx**3!r}\n")
PY
sed "s|shape: {box: {min: \[0, 0, 0\], max: \[0.04, 0.02, 0.004\]}}|nodes: {file: $out/plate.nodes}|" \
  "$here/pmb_precrack.yaml" > "$out/node_file.yaml"
grep -q "plate.nodes" "$out/node_file.yaml"
exec bash "$here/region_held.sh" "$1" "$2" "$out/node_file.yaml" "$out/run" "$4" "$5"
