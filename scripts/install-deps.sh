#!/usr/bin/env bash
# Install everything sandfish needs from Debian 12's archive (run as root).
# Idempotent: packages already present are left alone.
set -euo pipefail
packages=(
  build-essential cmake pkg-config git clang-format
  libbullet-dev libeigen3-dev libassimp-dev libhdf5-dev libgtest-dev
  libyaml-cpp-dev libcli11-dev libfmt-dev nlohmann-json3-dev
  python3 python3-numpy python3-h5py python3-matplotlib python3-scipy python3-yaml
  paraview python3-paraview xvfb
  slurm-wlm munge
)
# LAMMPS is only for the speed reference and cross-checks (scripts/bench_dem.py).
if [[ "${SANDFISH_WITH_LAMMPS:-0}" == 1 ]]; then packages+=(lammps openmpi-bin); fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""
  [[ $(id -u) -ne 0 ]] && SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
echo "sandfish dependencies installed."
