#!/usr/bin/env bash
# Installs dependencies, builds Release and runs the whole test suite.
# Usage: scripts/test.sh [BUILD_DIR] [extra cmake options...]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
shift || true
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh" "$build" "$@"
ctest --test-dir "$build" --output-on-failure -j "$(nproc)" --timeout 600
