#!/usr/bin/env bash
# The ablation table: 10 SynthRooms validation scenes (seeds 0-9, never used in training), ScanNet20,
# scannet convention, built-in models: backbone only vs UTTO and its ablations.
# Usage: scripts/ablation.sh [OUT=ablation-out]   (needs a built tree: scripts/test.sh or demo.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-ablation-out}
utto=${UTTO:-build/apps/utto/utto}
generator=${GENERATOR:-2}  # SynthRooms generator version (1: the first rooms)
backbone=${BACKBONE:-builtin}  # e.g. builtin:WEIGHTS.bin to score other weights
mkdir -p "$out/root"
"$utto" --quiet synth --generator "$generator" --count 10 --first-seed 0 --frames 1 --width 64 --height 48 --out "$out/root"
find "$out/root" -mindepth 1 -maxdepth 1 -type d -name 'synth_*' -printf '%f\n' | sort > "$out/root/val.txt"
methods=backbone,segment,utto-w1,utto-eta0,utto-all-evidence,utto-single-template,utto-no-sem,utto-no-geo,utto-no-plane,utto-m1,utto-m4,utto-m12
"$utto" --quiet run --dataset synthrooms --root "$out/root" --split val --backbone "$backbone" --methods "$methods" \
  --labelsets scannet20 --out "$out/run" --resume
"$utto" table "$out/run" --markdown "$out/table.md" --csv "$out/table.csv" --json "$out/table.json"
cat "$out/table.md"
