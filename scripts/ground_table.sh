#!/usr/bin/env bash
# The paper's Table 3 in simulation (docs/grounding.md): SynthRooms validation scenes, each scanned
# (`utto synth`, 300 noisy depth frames), reconstructed from depth alone (`utto reconstruct`; --gt
# stores the ground-truth alignment for scoring only), segmented with the built-in models as the
# backbone alone (`--no-utto`) and with UTTO, grounded (`utto ground`: queries chair, sofa, table,
# door and the other ScanNet20 object classes the room holds, start at the first camera) and
# scored against the reference mesh (`utto eval-ground`, goals mapped by the alignment found
# through the segment run.json). Steps already done are kept, so an interrupted run continues.
# With MODE=reference the reference meshes themselves are grounded (ground-truth labels, the
# rooms only: no scan, reconstruction or segmentation): the check that goals on correct labels hit.
# Usage: scripts/ground_table.sh [OUT=ground-table-out] [SEEDS="0 1 2 3 4 5 6 7 8 9"] [MODE=recon|reference]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-ground-table-out}
seeds=${2:-0 1 2 3 4 5 6 7 8 9}
mode_all=${3:-recon}
utto=${UTTO:-build/apps/utto/utto}
generator=${GENERATOR:-2}  # SynthRooms generator version (1: the first rooms)
[[ -x $utto ]] || { echo "build utto first: cmake --build build --target utto"; exit 1; }
mkdir -p "$out"
write_queries() {  # chair, sofa, table, door, then the other object classes of the room's scene.json
  /usr/bin/python3 - "$1" <<'PY'
import json, sys
names = {3: "cabinet", 4: "bed", 5: "chair", 6: "sofa", 7: "table", 8: "door", 9: "window",
         10: "bookshelf", 11: "picture", 12: "counter", 14: "desk", 16: "curtain",
         24: "refrigerator", 28: "shower curtain", 33: "toilet", 34: "sink", 36: "bathtub",
         39: "otherfurniture"}
present = {o["label"] for o in json.load(open(sys.argv[1]))["objects"]}
queries = ["chair", "sofa", "table", "door"]
queries += [n for i, n in sorted(names.items()) if i in present and n not in queries]
print("\n".join(queries))
PY
}
if [[ $mode_all == reference ]]; then
  args=()
  for s in $seeds; do
    scene=$(printf 'synth_%06d' "$s")
    gt="$out/reference_data/$scene/${scene}_gt.ply"
    [[ -f $gt ]] || "$utto" -q synth --generator "$generator" --seed "$s" --frames 1 --width 64 --height 48 --out "$out/reference_data"
    write_queries "$out/reference_data/$scene/scene.json" > "$out/queries_$s.txt"
    rm -rf "$out/ground_reference_$s"
    "$utto" -q ground --map "$gt" --classes scannet20 --goals "$out/queries_$s.txt" --out "$out/ground_reference_$s"
    args+=(--goals "$out/ground_reference_$s/goals.json" --gt "$gt")
  done
  "$utto" -q eval-ground "${args[@]}" --labelset scannet20 --align none --method "reference labels" \
    --out "$out/eval_reference.json"
  "$utto" table --ground "$out/eval_reference.json" --markdown "$out/table_reference.md"
  exit 0
fi
for s in $seeds; do
  scene=$(printf 'synth_%06d' "$s")
  data="$out/data/$scene"
  [[ -f $data/${scene}_gt.ply ]] || "$utto" -q synth --generator "$generator" --seed "$s" --frames 300 --out "$out/data"
  [[ -f $out/recon_$s/mesh.ply ]] || "$utto" -q reconstruct --input "$data" --out "$out/recon_$s" --gt
  write_queries "$data/scene.json" > "$out/queries_$s.txt"
  for mode in backbone utto; do
    seg="$out/seg_${mode}_$s"
    flags=()
    [[ $mode == backbone ]] && flags=(--no-utto)
    [[ -f $seg/labels.ply ]] || "$utto" -q segment --scene "$out/recon_$s/mesh.ply" --classes scannet20 "${flags[@]}" --out "$seg"
    rm -rf "$out/ground_${mode}_$s"
    "$utto" -q ground --map "$seg/labels.ply" --classes scannet20 --goals "$out/queries_$s.txt" --out "$out/ground_${mode}_$s"
  done
  echo "seed $s done"
done
for mode in backbone utto; do
  args=()
  for s in $seeds; do
    scene=$(printf 'synth_%06d' "$s")
    args+=(--goals "$out/ground_${mode}_$s/goals.json" --gt "$out/data/$scene/${scene}_gt.ply")
  done
  name=$([[ $mode == backbone ]] && echo "built-in backbone" || echo "built-in backbone + UTTO")
  "$utto" -q eval-ground "${args[@]}" --labelset scannet20 --align run --method "$name" --out "$out/eval_$mode.json"
done
"$utto" table --ground "$out/eval_backbone.json" "$out/eval_utto.json" --markdown "$out/table.md" --json "$out/table.json"
