#!/usr/bin/env bash
# Installs the dependencies, builds utto (Release) and runs the whole test suite with CTest, then
# runs clang-tidy over the recently changed sources (scripts/lint.sh, advisory).
# Usage: scripts/test.sh [--format] [--sanitize]
#   --format    also check the sources against .clang-format first (scripts/check-format.sh)
#   --sanitize  also build the sanitizer subset (the core, io, eval and models tests, CTest label
#               `sanitizer`) with AddressSanitizer + UndefinedBehaviorSanitizer and run it
# Environment: UTTO_WERROR=ON turns warnings into errors (CI sets it); UTTO_REQUIRE_DATA=1 makes
# the tests that read ../shared/data fail instead of skipping when it is absent (CI sets it);
# UTTO_TIDY_BUDGET=SECONDS bounds the clang-tidy pass (CI sets it); UTTO_TIDY_STRICT=1 makes its
# findings fatal.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh

format=0 sanitize=0
for arg in "$@"; do
  case $arg in
    --format) format=1 ;;
    --sanitize) sanitize=1 ;;
    *) echo "test.sh: unknown option $arg (expected --format or --sanitize)" >&2; exit 2 ;;
  esac
done
jobs=$(nproc)
common=(-G Ninja "-DUTTO_WERROR=${UTTO_WERROR:-OFF}")
if command -v ccache >/dev/null; then common+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi

if ((format)); then
  ./scripts/check-format.sh
fi

cmake -S . -B build "${common[@]}" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$jobs"
ctest --test-dir build --output-on-failure -j "$jobs" --timeout 900

# clang-tidy's findings fail the run only with UTTO_TIDY_STRICT=1: not every source has been
# checked clean yet (docs/reliability.md says how far the checks went).
if ! ./scripts/lint.sh && [[ ${UTTO_TIDY_STRICT:-0} == 1 ]]; then exit 1; fi

if ((sanitize)); then
  cmake -S . -B build-asan "${common[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DUTTO_SANITIZE=ON \
    -DUTTO_BUILD_BENCH=OFF >/dev/null
  cmake --build build-asan -j "$jobs" --target utto_sanitizer_tests
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan -L sanitizer --output-on-failure -j "$jobs" --timeout 900
fi
