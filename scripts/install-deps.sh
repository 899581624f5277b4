#!/usr/bin/env bash
# Installs what Peridot needs from Debian 12's packages, if anything is missing.
set -euo pipefail
packages=(build-essential cmake ninja-build pkg-config clang-format
  libyaml-cpp-dev libmuparser-dev libcli11-dev libfmt-dev nlohmann-json3-dev libexpat1-dev
  libeigen3-dev libhdf5-dev libgtest-dev libgmock-dev libbenchmark-dev libopenmpi-dev openmpi-bin
  libgmsh-dev gmsh  # Gmsh meshes (.msh blocks; the mesh tests make their meshes with it)
  libexodusii-dev  # Exodus II output and meshes (output.format: [exodus], nodes: {exodus: ...})
  libpetsc-real-dev  # PETSc: the quasi-static method newton_krylov (distributed Newton)
  python3-matplotlib python3-numpy pybind11-dev python3-dev  # the Python module and its test
  clang libclang-rt-dev libomp-dev)  # CI's sanitizer and fuzzing build (clang, libFuzzer, OpenMP)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "installing: ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
