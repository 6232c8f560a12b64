#!/usr/bin/env bash
# Installs utto's build and test dependencies from Debian 12 packages, and the page library of
# `utto view` (three.js, pinned by web/package-lock.json) into web/node_modules with `npm ci` when
# node and npm exist. Idempotent: when everything is in place it prints nothing and exits 0.
set -euo pipefail

packages=(
  cmake g++ make pkg-config ninja-build
  libeigen3-dev libnanoflann-dev libtbb-dev
  libcli11-dev nlohmann-json3-dev libspdlog-dev libfmt-dev
  zlib1g-dev libpng-dev libisal-dev
  libtesseract-dev tesseract-ocr-eng
  libembree-dev
  libopen3d-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libtorch-dev python3-torch python3-numpy wordnet-base
  chromium
  clang clang-format clang-tidy
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]} > 0)); then
  echo "install-deps: installing ${missing[*]}"
  SUDO=""
  if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# web/node_modules from the committed lock file; a stamp of the lock file's hash makes it a no-op
# when it is up to date.
web="$(cd "$(dirname "$0")/.." && pwd)/web"
if command -v npm >/dev/null 2>&1 && command -v node >/dev/null 2>&1; then
  lock_hash=$(sha256sum "$web/package-lock.json" | cut -d' ' -f1)
  stamp="$web/node_modules/.utto-lock-sha256"
  if [[ ! -f "$stamp" || "$(cat "$stamp")" != "$lock_hash" ]]; then
    echo "install-deps: npm ci --prefix web (three.js for utto view)"
    npm ci --prefix "$web" --no-audit --no-fund --loglevel=error >/dev/null
    echo "$lock_hash" > "$stamp"
  fi
fi
