#!/usr/bin/env bash
# LAMMPS PERI against Peridot on LAMMPS's examples/peri problem (see README.md).
# Usage: bench/lammps/run.sh [pmb|lps|both|ves|eps|inelastic|all] [extra compare.py options,
#        e.g. --rounds 5 --checks]   (both: pmb lps; inelastic: ves eps; all: the four)
# Installs Debian's lammps package if lmp is missing (needs root), checks that it has the PERI
# pair styles, builds Peridot if needed, then runs compare.py (alternating rounds, medians).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
which=${1:-both}
shift || true
if ! command -v lmp >/dev/null; then
  echo "lmp not found: installing Debian's lammps package" >&2
  apt-get install -y lammps
fi
help=$(lmp -h)
for style in peri/pmb peri/lps peri/ves peri/eps; do
  if ! grep -q "$style" <<<"$help"; then
    echo "this lmp lacks pair style $style (the PERI package); lmp -h lists its pair styles" >&2
    exit 1
  fi
done
grep -m1 "Large-scale Atomic" <<<"$help" >&2 || true
peridot=${PERIDOT:-$root/build/apps/peridot/peridot}
if [[ ! -x $peridot ]]; then
  "$root/scripts/build.sh" "$root/build"
fi
export OMP_NUM_THREADS=1
echo "load average before: $(cat /proc/loadavg)"
models=("$which")
[[ $which == both ]] && models=(pmb lps)
[[ $which == inelastic ]] && models=(ves eps)
[[ $which == all ]] && models=(pmb lps ves eps)
for m in "${models[@]}"; do
  /usr/bin/python3 "$here/compare.py" --model "$m" --peridot "$peridot" "$@"
done
echo "load average after: $(cat /proc/loadavg)"
