#!/usr/bin/env bash
# Installs the Debian 12 packages fowtccd needs. Used by both README commands
# and by .ci/run. Needs root (or sudo) and the Debian package mirror.
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libceres-dev libeigen3-dev libsuitesparse-dev libgflags-dev libgoogle-glog-dev
  liblapack-dev libopenblas0-serial
  libgtest-dev libyaml-cpp-dev nlohmann-json3-dev libmatio-dev
  coinor-libipopt-dev libsqlite3-dev libnlopt-cxx-dev
  libopenmpi-dev openmpi-bin
  python3 python3-dev python3-matplotlib python3-numpy pybind11-dev
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
