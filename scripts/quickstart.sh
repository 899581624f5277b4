#!/usr/bin/env bash
# Installs dependencies, builds Release and runs the Kalthoff-Winkler example into
# out/kalthoff-winkler (open out/kalthoff-winkler/fields.pvd in ParaView).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh" "$root/build"
cd "$root"
./build/apps/peridot/peridot run examples/kalthoff-winkler/kalthoff-winkler.yaml
