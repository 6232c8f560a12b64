#!/usr/bin/env bash
# Installs utto's build and test dependencies from Debian 12 packages.
# Idempotent: when every package is already installed it prints nothing and exits 0.
set -euo pipefail

packages=(
  cmake g++ make pkg-config ninja-build
  libeigen3-dev libnanoflann-dev libtbb-dev
  libcli11-dev nlohmann-json3-dev libspdlog-dev libfmt-dev
  zlib1g-dev libpng-dev
  libembree-dev
  libopen3d-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libtorch-dev python3-torch python3-numpy wordnet-base
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
((${#missing[@]} == 0)) && exit 0

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
