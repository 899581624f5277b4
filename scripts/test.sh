#!/usr/bin/env bash
# Installs dependencies, builds Release and runs the whole test suite.
# Usage: scripts/test.sh [BUILD_DIR] [extra cmake options...]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
shift || true
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh" "$build" "$@"
# One test per core: threads that wait at a barrier sleep rather than spin (tests/CMakeLists.txt
# gives each test one thread unless it asks for more).
export OMP_WAIT_POLICY=passive
ctest --test-dir "$build" --output-on-failure -j "$(nproc)" --timeout 600
