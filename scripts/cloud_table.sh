#!/usr/bin/env bash
# The mesh-vs-cloud table: the 10 SynthRooms validation scenes (seeds 0-9, never used in training)
# segmented as meshes and as point clouds of the same vertices (`--as-cloud`: no faces, no
# normals), ScanNet20, scannet convention, built-in models, with and without UTTO; per scene and
# over the split.
# Usage: scripts/cloud_table.sh [OUT=cloud-out]   (needs a built tree: scripts/test.sh or demo.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-cloud-out}
utto=${UTTO:-build/apps/utto/utto}
generator=${GENERATOR:-2}  # SynthRooms generator version (1: the first rooms)
backbone=${BACKBONE:-builtin}  # e.g. builtin:WEIGHTS.bin to score other weights
max_edge=${MAX_EDGE:-0.1}  # the reference meshes' longest grid edge (m): their vertex spacing
mkdir -p "$out/root"
"$utto" --quiet synth --generator "$generator" --max-edge "$max_edge" --count 10 --first-seed 0 --frames 1 --width 64 --height 48 --out "$out/root"
find "$out/root" -mindepth 1 -maxdepth 1 -type d -name 'synth_*' -printf '%f\n' | sort > "$out/root/val.txt"
"$utto" --quiet run --dataset synthrooms --root "$out/root" --split val --backbone "$backbone" \
  --methods backbone,backbone-cloud,segment,segment-cloud --labelsets scannet20 --out "$out/run" \
  --resume
"$utto" table "$out/run" --markdown "$out/table.md" --csv "$out/table.csv" --json "$out/table.json"
cat "$out/table.md"
# Per scene: mIoU of each form and the gap (cloud - mesh), from each job's metrics.json, in both
# conventions: scannet (every class present or predicted; a few stray vertices of a class the
# room lacks add a 0 to one scene's mean) and openscene (the classes the scene has).
/usr/bin/python3 - "$out/run" <<'PY' | tee "$out/per_scene.md"
import json, pathlib, sys
run = pathlib.Path(sys.argv[1])
def miou(method, scene, convention):
    m = json.loads((run / method / "scannet20" / scene / "metrics.json").read_text())
    if convention == "scannet":
        return 100 * m["miou"]
    ious = [c["tp"] / (c["tp"] + c["fp"] + c["fn"]) for c in m["classes"] if c["gt_points"] > 0]
    return 100 * sum(ious) / len(ious)
scenes = sorted(p.name for p in (run / "segment" / "scannet20").iterdir() if p.is_dir())
for convention in ("scannet", "openscene"):
    print(f"\nmIoU per scene, {convention} convention\n")
    print("| scene | backbone mesh | backbone cloud | gap | UTTO mesh | UTTO cloud | gap |")
    print("|---|---|---|---|---|---|---|")
    worst = 0.0
    for s in scenes:
        bm, bc = miou("backbone", s, convention), miou("backbone-cloud", s, convention)
        um, uc = miou("segment", s, convention), miou("segment-cloud", s, convention)
        worst = max(worst, abs(bc - bm), abs(uc - um))
        print(f"| {s} | {bm:.1f} | {bc:.1f} | {bc - bm:+.1f} | {um:.1f} | {uc:.1f} | {uc - um:+.1f} |")
    print(f"\nlargest |cloud - mesh| gap ({convention}): {worst:.1f} mIoU over {len(scenes)} scenes")
PY
