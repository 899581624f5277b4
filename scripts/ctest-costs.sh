#!/usr/bin/env bash
# Gives ctest the suite's longest tests (tests/long_tests.txt) as its cost data in a build
# directory that has none yet, so that `ctest -j` starts them first. A directory that has run
# the suite keeps the costs ctest measured there. Usage: scripts/ctest-costs.sh BUILD_DIR
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
costs="$1/Testing/Temporary/CTestCostData.txt"
[ -s "$costs" ] && exit 0
mkdir -p "$(dirname "$costs")"
{
  sed -e 's/#.*//' -e '/^[[:space:]]*$/d' "$root/tests/long_tests.txt" | awk '{print $1, 1, $2}'
  echo "---"
} >"$costs"
