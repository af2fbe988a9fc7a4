#!/usr/bin/env bash
# Installs FluoroSim's Debian 12 build and test dependencies; skips what is present.
set -euo pipefail
PACKAGES=(
  build-essential cmake pkg-config git
  nlohmann-json3-dev libglm-dev libtinyobjloader-dev libtet1.5-dev libstb-dev catch2
  libtiff-dev libfftw3-dev libopenblas-dev libnlopt-dev zlib1g-dev
  libimgui-dev libglfw3-dev libglew-dev libgl-dev libegl-dev libegl1-mesa-dev libgl1-mesa-dri libglx-mesa0
  xvfb xauth
  python3 python3-numpy python3-scipy python3-tifffile python3-matplotlib python3-jsonschema
  clang libclang-rt-14-dev
  imagej
)
missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
