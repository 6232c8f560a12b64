#!/usr/bin/env bash
# Reconstruction on SynthRooms: for each seed, synthesise a 300-frame noisy depth sequence, reconstruct
# it from depth alone (`utto reconstruct --gt`: ATE after SE(3) alignment), score the mesh
# against the reference (`utto eval-recon`: F-score at 1/2/5 cm) and against its observable part
# (SCENE_observable.ply: the faces some camera in the room can see) and against the part this scan
# saw (SCENE_scanned.ply: the reference split into <= 5 cm pieces, those some frame of the scan
# sees within the sensor's range; the culling SLAM evaluations on synthetic rooms apply), then
# segment the reconstructed mesh.ply as written (built-in models, ScanNet20) and the reference mesh
# itself, evaluate both against the reference labels (`utto eval`, labels transferred by nearest
# neighbour) and print one table row per seed.
# The reconstruction never reads a pose and segmentation never sees one: it runs on mesh.ply in
# the run's own gravity frame (Z up, floor at z = 0, from the geometry), and `utto eval --align
# run` maps the labels into the reference frame by the run's ground-truth alignment (evaluation
# only), found through the segment run.json that names the mesh.
# Usage: scripts/recon_synthrooms.sh OUT [SEEDS]   (default seeds "0 1 2 3 4")
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: scripts/recon_synthrooms.sh OUT [SEEDS]}
seeds=${2:-0 1 2 3 4}
utto=${UTTO:-build/apps/utto/utto}
generator=${GENERATOR:-2}  # SynthRooms generator version (1: the first rooms)
[[ -x $utto ]] || { echo "build utto first: cmake --build build --target utto"; exit 1; }
mkdir -p "$out"
metric() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }
rows=()
for s in $seeds; do
  scene=$(printf 'synth_%06d' "$s")
  gt="$out/data/$scene/${scene}_gt.ply"
  [[ -f $gt ]] || "$utto" -q synth --generator "$generator" --seed "$s" --frames 300 --out "$out/data"
  rm -rf "$out/recon_$s" "$out/seg_recon_$s" "$out/seg_ref_$s"
  "$utto" -q reconstruct --input "$out/data/$scene" --out "$out/recon_$s" --gt
  # mesh.ply is in the first camera's frame: eval-recon maps it by the alignment in run.json.
  "$utto" -q eval-recon --mesh "$out/recon_$s/mesh.ply" --ref "$gt" --align run --json "$out/recon_$s/eval_recon.json"
  "$utto" -q eval-recon --mesh "$out/recon_$s/mesh.ply" --ref "${gt%_gt.ply}_observable.ply" --align run \
    --json "$out/recon_$s/eval_recon_observable.json"
  "$utto" -q eval-recon --mesh "$out/recon_$s/mesh.ply" --ref "${gt%_gt.ply}_scanned.ply" --align run \
    --json "$out/recon_$s/eval_recon_scanned.json"
  "$utto" -q segment --scene "$out/recon_$s/mesh.ply" --classes scannet20 --out "$out/seg_recon_$s"
  run=(--align run)  # through seg_recon_S/run.json, which names recon_S/mesh.ply, to recon_S/run.json
  "$utto" -q eval --pred "$out/seg_recon_$s/labels.ply" --gt "$gt" --labelset scannet20 "${run[@]}" --out "$out/seg_recon_$s/metrics.json"
  "$utto" -q segment --scene "$gt" --classes scannet20 --out "$out/seg_ref_$s"
  "$utto" -q eval --pred "$out/seg_ref_$s/labels.ply" --gt "$gt" --labelset scannet20 --out "$out/seg_ref_$s/metrics.json"
  # The per-scene figures again with classes absent from the scene left out of the mean
  # (openscene convention), and the reconstruction's labels on the part of the reference the scan
  # saw (SCENE_scanned.ply): segmentation quality apart from coverage.
  "$utto" -q eval --pred "$out/seg_recon_$s/labels.ply" --gt "$gt" --labelset scannet20 --convention openscene "${run[@]}" \
    --out "$out/seg_recon_$s/metrics_openscene.json"
  "$utto" -q eval --pred "$out/seg_ref_$s/labels.ply" --gt "$gt" --labelset scannet20 --convention openscene \
    --out "$out/seg_ref_$s/metrics_openscene.json"
  "$utto" -q eval --pred "$out/seg_recon_$s/labels.ply" --gt "${gt%_gt.ply}_scanned.ply" --labelset scannet20 \
    --convention openscene "${run[@]}" --out "$out/seg_recon_$s/metrics_scanned_openscene.json"
  r="$out/recon_$s"
  row=$(printf '| %s | %.2f | %d | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.1f | %.1f | %.1f | %.1f | %.1f |' "$s" \
    "$(metric "$r/run.json" "100*d['ground_truth']['ate_rmse_m']")" \
    "$(metric "$r/run.json" "len(d['frames']['dropped'])")" \
    "$(metric "$r/eval_recon.json" "d['scores'][0]['fscore']")" \
    "$(metric "$r/eval_recon.json" "d['scores'][1]['fscore']")" \
    "$(metric "$r/eval_recon.json" "d['scores'][2]['fscore']")" \
    "$(metric "$r/eval_recon.json" "d['scores'][2]['recall']")" \
    "$(metric "$r/eval_recon_observable.json" "d['scores'][2]['fscore']")" \
    "$(metric "$r/eval_recon_observable.json" "d['scores'][2]['recall']")" \
    "$(metric "$r/eval_recon_scanned.json" "d['scores'][1]['fscore']")" \
    "$(metric "$r/eval_recon_scanned.json" "d['scores'][2]['fscore']")" \
    "$(metric "$r/eval_recon_scanned.json" "d['scores'][2]['recall']")" \
    "$(metric "$out/seg_recon_$s/metrics.json" "100*d['miou']")" \
    "$(metric "$out/seg_ref_$s/metrics.json" "100*d['miou']")" \
    "$(metric "$out/seg_recon_$s/metrics_openscene.json" "100*d['miou']")" \
    "$(metric "$out/seg_ref_$s/metrics_openscene.json" "100*d['miou']")" \
    "$(metric "$out/seg_recon_$s/metrics_scanned_openscene.json" "100*d['miou']")")
  rows+=("$row")
  echo "$row"
done
{
  echo "| seed | ATE RMSE (cm) | frames dropped | F@1cm | F@2cm | F@5cm | recall@5cm | F@5cm observable | recall@5cm observable | F@2cm scanned | F@5cm scanned | recall@5cm scanned | mIoU recon mesh | mIoU reference mesh | mIoU recon (openscene) | mIoU reference (openscene) | mIoU recon on scanned part (openscene) |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
  printf '%s\n' "${rows[@]}"
} | tee "$out/table.md"
