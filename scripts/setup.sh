#!/usr/bin/env bash
# Installs plcbc's Debian packages (idempotent: apt only runs when one is missing),
# then configures and builds into build/, with MPI (OpenMPI: `mpirun -np K plcbc solve`, and
# its tests) and SUMO (netconvert and libsumo: the env traffic-sumo). Usage: bash scripts/setup.sh
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(build-essential cmake pkg-config libeigen3-dev libtorch-dev coinor-libclp-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libtbb-dev libgtest-dev libzstd-dev
  python3-matplotlib python3-numpy python3-scipy libopenblas0-pthread libopenblas-dev
  python3-dev python3-pybind11 python3-pytest libopenmpi-dev openmpi-bin sumo)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  echo "setup: installing ${missing[*]}"
  $SUDO apt-get update
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi

JOBS=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPLCBC_WITH_MPI=ON
cmake --build build -j"$JOBS"
