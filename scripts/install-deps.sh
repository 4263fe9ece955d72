#!/usr/bin/env bash
# Installs the Debian packages that sges needs to build, test and benchmark, skipping those already there.
# Usage: scripts/install-deps.sh [--print]   (--print lists the packages and exits)
set -euo pipefail

packages=(
  build-essential cmake ccache
  libeigen3-dev librandom123-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libmujoco-dev
  libopenmpi-dev openmpi-bin
  gnuplot-nox
  clang libclang-rt-14-dev
  python3-dev python3-venv python3-setuptools python3-pip pybind11-dev python3-pybind11
  python3-numpy python3-pytest python3-matplotlib python3-cmaes
)

if [[ "${1:-}" == "--print" ]]; then
  printf '%s\n' "${packages[@]}"
  exit 0
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
