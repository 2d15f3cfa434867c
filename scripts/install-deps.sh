#!/usr/bin/env bash
# Installs every Debian 12 package sfsat needs to build, test and run.
# Non-interactive and idempotent: packages already present are left as they are.
set -euo pipefail

packages=(
  cmake g++ pkg-config make
  libeigen3-dev
  libopencv-dev
  libosmesa6-dev libegl-dev libgles-dev libgl-dev libgl1-mesa-dri
  libceres-dev
  libtinygltf-dev libstb-dev nlohmann-json3-dev
  libyaml-cpp-dev
  libcli11-dev
  libdeflate-dev
  libgtest-dev libgmock-dev libbenchmark-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -q
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
echo "install-deps: done"
