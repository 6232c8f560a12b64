#!/usr/bin/env bash
# Builds the libFuzzer targets of the file readers (tests/fuzz, clang, ASan+UBSan) in build-fuzz/
# and runs each for RUNS executions, one target at a time, with a 1 s limit per input and a 2 GiB
# memory limit. An input that crashes, leaks, hangs or runs out of memory is copied to
# tests/fuzz/regressions/<target>/, which the CTest test fuzz_replay.<target> replays in every
# build. Prints one line per target: executions, seconds, result.
# Usage: scripts/fuzz.sh [RUNS=1000000] [TARGET...]   (targets: tests/fuzz/fuzz_<TARGET>.cpp)
# Environment: UTTO_FUZZ_MAX_TIME (seconds per target, a safety cap; default 3600), UTTO_DATA_DIR
# (the folder holding clip/, for clip_text), JOBS (build jobs), UTTO_FUZZ_NO_BUILD=1 (run the
# targets already built in build-fuzz/).
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-1000000}
(($# > 0)) && shift
max_time=${UTTO_FUZZ_MAX_TIME:-3600}
if (($# > 0)); then
  targets=("$@")
else
  targets=()
  for f in tests/fuzz/fuzz_*.cpp; do
    t=$(basename "$f" .cpp)
    targets+=("${t#fuzz_}")
  done
fi

if [[ ${UTTO_FUZZ_NO_BUILD:-0} != 1 ]]; then
  launcher=()
  if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
  cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DUTTO_FUZZ=ON -DUTTO_BUILD_BENCH=OFF "${launcher[@]}" >/dev/null
  cmake --build build-fuzz -j "${JOBS:-2}" --target "${targets[@]/#/fuzz_}"
fi

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
table=()
status=0
for t in "${targets[@]}"; do
  work=build-fuzz/fuzz-work/$t
  mkdir -p "$work/corpus" "$work/artifacts"
  rm -f "$work"/artifacts/*
  seeds=tests/fuzz/corpus/$t
  log=$work/fuzz.log
  echo "fuzzing $t: $runs executions (log $log)"
  set +e
  "build-fuzz/tests/fuzz/fuzz_$t" -runs="$runs" -max_total_time="$max_time" -timeout=1 \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$work/artifacts/" \
    "$work/corpus" "$seeds" >"$log" 2>&1
  rc=$?
  set -e
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  secs=$(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$log" | tail -1)
  result=ok
  if ((rc != 0)); then
    result=crash
    grep -q 'libFuzzer: timeout' "$log" && result=timeout
    grep -q 'LeakSanitizer' "$log" && result=leak
    grep -q 'out-of-memory\|malloc limit' "$log" && result=oom
    status=1
  fi
  for a in "$work"/artifacts/*; do
    [[ -f $a ]] || continue
    mkdir -p "tests/fuzz/regressions/$t"
    cp "$a" "tests/fuzz/regressions/$t/"
    result="$result (kept tests/fuzz/regressions/$t/$(basename "$a"))"
  done
  table+=("$(printf '%-22s %12s %8s  %s' "$t" "${execs:-?}" "${secs:-?}" "$result")")
done

printf '%-22s %12s %8s  %s\n' target executions seconds result
printf '%s\n' "${table[@]}"
exit $status
