#!/usr/bin/env bash
# Long SynthRooms scans: for each seed, a closed walk of FRAMES frames (default 1000: whole rounds
# that end where they started, every round revisiting the last one's surfaces), reconstructed from
# depth alone (`utto reconstruct --gt`), scored by ATE after SE(3) alignment and by F@5cm against
# the part of the reference the scan saw (SCENE_scanned.ply), with the loop closures the back-end
# found and the frames per second end to end. One table row per seed.
# Usage: scripts/recon_long.sh OUT [SEEDS]   (default seeds "0 1 2 3 4 5 6 7 8 9"; FRAMES, GENERATOR,
# UTTO and RECON_ARGS from the environment)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: scripts/recon_long.sh OUT [SEEDS]}
seeds=${2:-0 1 2 3 4 5 6 7 8 9}
frames=${FRAMES:-1000}
generator=${GENERATOR:-2}
utto=${UTTO:-build/apps/utto/utto}
read -r -a extra <<< "${RECON_ARGS:-}"
[[ -x $utto ]] || { echo "build utto first: cmake --build build --target utto"; exit 1; }
mkdir -p "$out"
metric() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }
rows=()
for s in $seeds; do
  scene=$(printf 'synth_%06d' "$s")
  data="$out/data_g${generator}_f${frames}"
  [[ -f $data/$scene/scene.json ]] ||
    "$utto" -q synth --generator "$generator" --seed "$s" --frames "$frames" --out "$data"
  r="$out/recon_$s"
  rm -rf "$r"
  "$utto" -q reconstruct --input "$data/$scene" --out "$r" --gt "${extra[@]}"
  "$utto" -q eval-recon --mesh "$r/mesh.ply" --ref "$data/$scene/${scene}_scanned.ply" --align run \
    --json "$r/eval_recon_scanned.json"
  row=$(printf '| %s | %d | %s | %.2f | %.2f | %d | %.3f | %s | %.1f |' "$s" "$frames" \
    "$(metric "$data/$scene/scene.json" "d['trajectory']['rounds']")" \
    "$(metric "$r/run.json" "100*d['ground_truth']['ate_rmse_m']")" \
    "$(metric "$r/run.json" "100*d['ground_truth']['ate_max_m']")" \
    "$(metric "$r/run.json" "len(d['frames']['dropped'])")" \
    "$(metric "$r/eval_recon_scanned.json" "d['scores'][2]['fscore']")" \
    "$(metric "$r/run.json" "'%d / %d / %d' % (d['pose_graph'].get('loop_pairs_tested', 0), d['pose_graph'].get('loop_candidates', 0), d['pose_graph'].get('loop_edges_kept', 0))")" \
    "$(metric "$r/run.json" "d['frames']['used'] / d['seconds']['total']")")
  rows+=("$row")
  echo "$row"
done
{
  echo "| seed | frames | rounds | ATE RMSE (cm) | ATE max (cm) | frames dropped | F@5cm scanned | loops tested / accepted / kept | fps end to end |"
  echo "|---|---|---|---|---|---|---|---|---|"
  printf '%s\n' "${rows[@]}"
} | tee "$out/table.md"
