#!/usr/bin/env bash
# Installs utto's build and test dependencies from Debian 12 packages, and with `npm ci` when node
# and npm exist: the page library of `utto view` (three.js, pinned by web/package-lock.json) into
# web/node_modules, and the ppocr OCR engine (PP-OCRv4 models and ONNX Runtime, pinned by
# tools/ppocr/package-lock.json) into tools/ppocr/node_modules. Idempotent: when everything is in
# place it prints nothing and exits 0.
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
  pybind11-dev python3-dev python3-pytest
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

# node_modules from the committed lock files; a stamp of each lock file's hash makes it a no-op
# when it is up to date. tools/ppocr installs without package scripts: onnxruntime-node's would
# fetch GPU builds from elsewhere, and its CPU build is in the package itself.
root="$(cd "$(dirname "$0")/.." && pwd)"
npm_install() {  # folder, what it is for, extra npm flags
  local dir="$1" what="$2"
  shift 2
  local lock_hash stamp
  lock_hash=$(sha256sum "$dir/package-lock.json" | cut -d' ' -f1)
  stamp="$dir/node_modules/.utto-lock-sha256"
  if [[ ! -f "$stamp" || "$(cat "$stamp")" != "$lock_hash" ]]; then
    echo "install-deps: npm ci --prefix ${dir#"$root"/} ($what)"
    npm ci --prefix "$dir" --no-audit --no-fund --loglevel=error "$@" >/dev/null
    echo "$lock_hash" > "$stamp"
  fi
}
if command -v npm >/dev/null 2>&1 && command -v node >/dev/null 2>&1; then
  npm_install "$root/web" "three.js for utto view"
  npm_install "$root/tools/ppocr" "PP-OCRv4 for utto ocr --engine ppocr" --ignore-scripts
fi
