#!/usr/bin/env bash
# Gives ctest the suite's longest tests (tests/long_tests.txt, or LIST) as its cost data in a
# build directory that has none yet, so that `ctest -j` starts them first. A directory that has
# run the suite keeps the costs ctest measured there. The sanitizer stage of .ci/run passes
# tests/long_tests_sanitizer.txt: its order differs (the MPI tests are long under ASan).
# Usage: scripts/ctest-costs.sh BUILD_DIR [LIST]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
costs="$1/Testing/Temporary/CTestCostData.txt"
[ -s "$costs" ] && exit 0
mkdir -p "$(dirname "$costs")"
{
  sed -e 's/#.*//' -e '/^[[:space:]]*$/d' "${2:-$root/tests/long_tests.txt}" | awk '{print $1, 1, $2}'
  echo "---"
} >"$costs"
