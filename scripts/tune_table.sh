#!/usr/bin/env bash
# How the UTTO defaults were chosen: SynthRooms validation seeds 10-39 (disjoint from the seeds 0-9
# of the ablation table, never used in training), their geometry-only reference meshes, segmented
# with `utto segment` and each flag set below, ScanNet20, scannet convention, one confusion over the
# 30 scenes (per-class tp/fp/fn summed). Each line: the flags, mIoU, mAcc.
# Usage: scripts/tune_table.sh [OUT=tune-out] ['FLAGS' ...]   (needs a built tree)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-tune-out}
shift || true
utto=${UTTO:-build/apps/utto/utto}
generator=${GENERATOR:-2}  # SynthRooms generator version (1: the first rooms)
[[ -x $utto ]] || { echo "build utto first: cmake --build build --target utto"; exit 1; }
if (($# == 0)); then
  set -- "" "--eta 0" "--lambda-s 0" "--geo-plane 0" "--prototype-min-reliability 0 --prototype-reliable-share false" \
    "--lambda-g 1 --lambda-s 0.5 --geo-plane 0" "--lambda-g 3" "--lambda-g 10" "--lambda-s 0.3" \
    "--eta 0.1" "--edge-gate uncertain"
fi
mkdir -p "$out/root"
"$utto" -q synth --generator "$generator" --count 30 --first-seed 10 --frames 1 --width 64 --height 48 --out "$out/root"
printf '| flags | mIoU | mAcc |\n|---|---:|---:|\n' > "$out/tune_table.md"
for flags in "$@"; do
  tag=$(printf '%s' "default $flags" | tr -c 'A-Za-z0-9.\n-' '_')
  for s in $(seq 10 39); do
    scene=$(printf 'synth_%06d' "$s")
    seg="$out/$tag/$scene"
    if [[ ! -f $seg/metrics.json ]]; then
      # shellcheck disable=SC2086  # the flags are words
      "$utto" -q segment --scene "$out/root/$scene/${scene}_gt.ply" --classes scannet20 $flags --out "$seg" &&
        "$utto" -q eval --pred "$seg/labels.ply" --gt "$out/root/$scene/${scene}_gt.ply" --labelset scannet20 \
          --out "$seg/metrics.json" &
      (($(jobs -r | wc -l) >= 2)) && wait -n
    fi
  done
  wait
  /usr/bin/python3 - "$out/$tag" "${flags:-(defaults)}" <<'PY' | tee -a "$out/tune_table.md"
import json, pathlib, sys
tp, fp, fn = {}, {}, {}
for f in sorted(pathlib.Path(sys.argv[1]).glob("*/metrics.json")):
    for c in json.loads(f.read_text())["classes"]:
        k = c["name"]
        tp[k] = tp.get(k, 0) + c["tp"]; fp[k] = fp.get(k, 0) + c["fp"]; fn[k] = fn.get(k, 0) + c["fn"]
iou = [tp[k] / (tp[k] + fp[k] + fn[k]) for k in tp if tp[k] + fp[k] + fn[k] > 0]
acc = [tp[k] / (tp[k] + fn[k]) for k in tp if tp[k] + fn[k] > 0]
print(f"| `{sys.argv[2]}` | {100 * sum(iou) / len(iou):.1f} | {100 * sum(acc) / len(acc):.1f} |")
PY
done
