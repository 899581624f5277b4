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
# The cores are counted before that: GNU nproc answers OMP_NUM_THREADS when it is set (it gave 1,
# and the suite ran one test at a time).
cores=$(env -u OMP_NUM_THREADS -u OMP_THREAD_LIMIT nproc)
export OMP_WAIT_POLICY=passive OMP_NUM_THREADS=1
"$root/scripts/ctest-costs.sh" "$build"
ctest --test-dir "$build" --output-on-failure -j "$cores" --timeout 600
