#!/usr/bin/env bash
# Installs the dependencies, builds utto (Release) and runs the whole test suite with CTest.
# Usage: scripts/test.sh [--sanitize]   (--sanitize: an ASan+UBSan build in build-asan/)
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh

build_dir=build
extra=()
if [[ ${1:-} == --sanitize ]]; then
  build_dir=build-asan
  extra=(-DUTTO_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DUTTO_BUILD_BENCH=OFF)
fi
jobs=$(nproc)
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release "${extra[@]}" >/dev/null
cmake --build "$build_dir" -j "$jobs"
ctest --test-dir "$build_dir" --output-on-failure -j "$jobs" --timeout 900
