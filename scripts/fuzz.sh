#!/usr/bin/env bash
# Runs each libFuzzer harness (tests/fuzz) for SECONDS under ASan + UBSan, from its seed corpus
# (and, for decks, the malformed-input corpus); fails if any finds a crash, a hang (an input
# that takes over 10 s), a leak or an allocation over 2 GiB. The build must be a clang one with
# -DPERIDOT_SANITIZE=ON -DPERIDOT_FUZZ=ON. The inputs each run adds are kept in
# BUILD_DIR/fuzz/NAME (the next run starts from them), a failing input and the run's log next
# to them. Usage: scripts/fuzz.sh BUILD_DIR [SECONDS]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "$1" && pwd)
seconds=${2:-60}
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
cd "$root"

# NAME MAX_LEN: inputs of at most MAX_LEN bytes (the seeds' largest is 6 kB).
harnesses=("deck 8192" "node_file 8192" "expression 256" "frames 8192")
run() {
  local name=$1 len=$2 work="$build/fuzz/$1"
  local extra=()
  [ "$name" = deck ] && extra=(tests/corpus/malformed)
  mkdir -p "$work/corpus"
  local rc=0
  "$build/tests/fuzz/fuzz_$name" -max_total_time="$seconds" -max_len="$len" -timeout=10 \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$work/" \
    "$work/corpus" "tests/fuzz/$name/seeds" "${extra[@]}" >"$work/log.txt" 2>&1 || rc=$?
  echo "$rc" >"$work/status"
}

# As many at once as there are cores (counted without OMP_NUM_THREADS, which GNU nproc answers:
# .ci/run sets it to 1 before this).
cores=$(env -u OMP_NUM_THREADS -u OMP_THREAD_LIMIT nproc)
running=0
for h in "${harnesses[@]}"; do
  read -r name len <<<"$h"
  rm -f "$build/fuzz/$name/status"
  run "$name" "$len" &
  running=$((running + 1))
  if ((running >= cores)); then
    wait -n || true
    running=$((running - 1))
  fi
done
wait

failed=0
for h in "${harnesses[@]}"; do
  read -r name len <<<"$h"
  work="$build/fuzz/$name"
  status=$(cat "$work/status" 2>/dev/null || echo "?")
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/log.txt")
  if [ "$status" = 0 ]; then
    echo "fuzz_$name: ${runs:-?} inputs in $seconds s, no failure"
  else
    echo "fuzz_$name: FAILED (exit status $status) after ${runs:-?} inputs; input and log in $work:"
    grep -a -E 'ERROR|SUMMARY|Test unit written|what\(\)' "$work/log.txt" | head -20 || true
    failed=1
  fi
done
exit "$failed"
