#!/usr/bin/env bash
# Installs every Debian 12 package polyhex needs to build, test and benchmark.
# Idempotent and non-interactive: packages already present are skipped.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config
  libeigen3-dev libsuitesparse-dev libopenblas-dev
  libtet1.5-dev
  libopenvdb-dev libboost-iostreams-dev libtbb-dev
  libvtk9-dev
  libgtest-dev libcli11-dev nlohmann-json3-dev
  libnlopt-cxx-dev libcgal-dev
  gmsh python3-vtk9 python3-meshio python3-numpy tetgen time
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
