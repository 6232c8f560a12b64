#!/usr/bin/env bash
# The page of a 500k-vertex segmented scene (`utto view`): its size, the time to write it, and the
# time to its first drawn frame in headless Chromium on this machine's cores, measured by the page
# itself (performance.now() once the frame's pixels read back, from navigation start), three runs.
# Writes bench/results/view_page.json with the machine described (and its load average: other
# work on the cores slows the software renderer).
# Usage: bench/view_page.sh [BUILD_DIR] [VERTICES]   (defaults: build, 500000)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
vertices=${2:-500000}
chromium=${UTTO_CHROMIUM:-/usr/bin/chromium}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$build/bench/make_view_scene" "$work/run" "$vertices" > /dev/null
start=$(date +%s.%N)
"$build/apps/utto/utto" --quiet view "$work/run" --out "$work/view.html"
write_s=$(awk "BEGIN{printf \"%.2f\", $(date +%s.%N) - $start}")
bytes=$(stat -c %s "$work/view.html")
page_vertices=$(grep -o '"vertices":[0-9]*' "$work/view.html" | head -1 | cut -d: -f2)
times=()
stages=()
for run in 1 2 3; do
  profile=$(mktemp -d -p "$work")
  dom=$(timeout 120 "$chromium" --headless --no-sandbox --disable-gpu --enable-unsafe-swiftshader --disable-quic \
          --no-first-run --disable-background-networking --disable-component-update --disable-sync \
          --disable-dev-shm-usage --user-data-dir="$profile" --window-size=1280,800 --dump-dom \
          "file://$work/view.html#colour=label" 2> /dev/null)
  ms=$(grep -o 'data-first-frame-ms="[0-9]*"' <<< "$dom" | grep -o '[0-9]*')
  [[ -n "$ms" ]] || { echo "view_page: the page did not report a first frame (run $run)" >&2; exit 1; }
  times+=("$ms")
  stages+=("\"$(grep -o 'data-stages-ms="[0-9,]*"' <<< "$dom" | cut -d'"' -f2)\"")
done
cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')
version=$("$chromium" --version 2> /dev/null | head -1)
mkdir -p bench/results
cat > bench/results/view_page.json <<JSON
{
  "context": {
    "date": "$(date -u +%Y-%m-%dT%H:%M:%SZ)",
    "cores": $(nproc),
    "cpu_model": "$cpu",
    "browser": "$version, headless, SwiftShader (software WebGL)",
    "window": "1280x800",
    "load_avg": "$(cut -d' ' -f1-3 /proc/loadavg)"
  },
  "scene_vertices": $vertices,
  "page_vertices": $page_vertices,
  "page_bytes": $bytes,
  "write_s": $write_s,
  "first_frame_ms": [$(IFS=,; echo "${times[*]}")],
  "stages_ms": "parse, decode, build, first frame per run",
  "stages": [$(IFS=,; echo "${stages[*]}")]
}
JSON
cat bench/results/view_page.json
