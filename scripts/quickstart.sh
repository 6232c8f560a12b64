#!/usr/bin/env bash
# The README's quick start: a small SynthRooms scan (validation seed 7, 100 depth frames at
# 320x240), reconstructed from depth alone, segmented with the built-in models and UTTO, and
# scored against the part of the room's ground truth those frames saw (SCENE_scanned.ply). Only
# `utto eval` reads the labels and the true poses (`reconstruct --gt` records their alignment).
# Usage: scripts/quickstart.sh [OUT=quickstart-out]   (binary: $UTTO, default build/apps/utto/utto)
set -euo pipefail
out=${1:-quickstart-out}
utto=${UTTO:-build/apps/utto/utto}
generator=${GENERATOR:-2}  # SynthRooms generator version (1: the first rooms)
scene=synth_000007

rm -rf "$out/synth" "$out/recon" "$out/segment" "$out/metrics.json"
"$utto" synth --generator "$generator" --seed 7 --frames 100 --width 320 --height 240 --out "$out/synth"
"$utto" reconstruct --input "$out/synth/$scene" --out "$out/recon" --gt
"$utto" segment --scene "$out/recon/mesh.ply" --classes scannet20 --out "$out/segment"
"$utto" eval --pred "$out/segment/labels.ply" --gt "$out/synth/$scene/${scene}_scanned.ply" \
  --convention openscene --out "$out/metrics.json"

for f in "synth/$scene/${scene}_scanned.ply" recon/mesh.ply recon/trajectory.txt recon/run.json \
  segment/labels.ply segment/labels_top.png segment/run.json metrics.json; do
  if [[ ! -s "$out/$f" ]]; then
    echo "quickstart: $out/$f is missing or empty" >&2
    exit 1
  fi
done
grep -q '"miou"' "$out/metrics.json" || { echo "quickstart: no miou in $out/metrics.json" >&2; exit 1; }
echo "quickstart: outputs under $out/"
