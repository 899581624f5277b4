#!/usr/bin/env bash
# Counts the outcomes of the malformed-input corpus: runs the binary on every entry of
# tests/corpus/malformed the way its test does (peridot check, and peridot run for the entries
# marked 'command: run') and tallies what came out. Usage: tests/corpus/summary.sh BUILD_DIR
# The test (ctest -R MalformedInput) checks each message; this gives the figures of
# docs/validation.md.
set -uo pipefail
build=${1:?usage: summary.sh BUILD_DIR}
peridot="$build/apps/peridot/peridot"
corpus=$(cd "$(dirname "$0")/malformed" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
entries=0 errors=0 warnings=0 located=0 crashed=0 hung=0 other=0
for deck in "$corpus"/*.yaml; do
  entries=$((entries + 1))
  expect=$(sed -n 's/^# expect: *//p' "$deck")
  where=$(sed -n 's/^# where: *//p' "$deck")
  file=$(sed -n 's/^# file: *//p' "$deck")
  command=$(sed -n 's/^# command: *//p' "$deck")
  line=${where%% *}
  key=${where#* }
  named="$deck"
  [ -n "$file" ] && named="$corpus/$file"
  if [ "$command" = run ]; then
    args=(run "$deck" -q -o "$work/out")
  else
    args=(check "$deck")
  fi
  rm -rf "$work/out"
  ( ulimit -v 8388608; OMP_NUM_THREADS=2 timeout 60 "$peridot" "${args[@]}" ) \
    > "$work/stdout" 2> "$work/stderr"
  status=$?
  kind=error
  [ "$expect" = warning ] && kind=warning
  prefix="$named:$line:"
  [ "$key" != "-" ] && keypart="'$key': " || keypart=""
  found=0
  if grep -q "^$(printf '%s' "$prefix" | sed 's/[.[\*^$/]/\\&/g')[0-9]*: $kind: $(printf '%s' "$keypart" | sed 's/[.[\*^$/]/\\&/g')" "$work/stdout" "$work/stderr"; then
    found=1
  fi
  if [ $status -eq 124 ]; then
    hung=$((hung + 1)); echo "HUNG    $(basename "$deck")"
  elif [ $status -gt 128 ]; then
    crashed=$((crashed + 1)); echo "CRASHED $(basename "$deck") (signal $((status - 128)))"
  elif [ "$kind" = error ] && [ $status -eq 2 ]; then
    errors=$((errors + 1)); located=$((located + found))
    [ $found -eq 1 ] || echo "UNLOCATED $(basename "$deck"): $(head -1 "$work/stderr")"
  elif [ "$kind" = warning ] && [ $status -eq 0 ] && [ $found -eq 1 ]; then
    warnings=$((warnings + 1)); located=$((located + 1))
  else
    other=$((other + 1)); echo "OTHER   $(basename "$deck") (exit $status): $(head -1 "$work/stderr")"
  fi
done
echo "entries $entries: errors (exit 2) $errors, warnings (exit 0) $warnings, of which" \
     "at the expected file, line and key $located; crashed $crashed, hung $hung, other $other"
