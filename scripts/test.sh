#!/usr/bin/env bash
# Installs dependencies, builds Release and runs the whole test suite.
# Usage: scripts/test.sh [BUILD_DIR] [extra cmake options...]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
shift || true
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh" "$build" "$@"
# One test per core: each on one thread unless it asks for more (also in sanitizer builds, whose
# tests get no environment from tests/CMakeLists.txt), and threads that wait sleep, not spin.
export OMP_WAIT_POLICY=passive OMP_NUM_THREADS=1
"$root/scripts/ctest-costs.sh" "$build"
ctest --test-dir "$build" --output-on-failure -j "$(nproc)" --timeout 600
