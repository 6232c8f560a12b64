#!/usr/bin/env bash
# Segmenting depth-only reconstructions: SynthRooms validation scenes, each scanned (300 noisy
# depth frames), reconstructed from depth alone (`utto reconstruct`; --gt stores the ground-truth
# alignment for scoring only), segmented as written with the built-in models, backbone alone
# (`--no-utto`) and with UTTO, and with UTTO as the point cloud of the mesh's vertices
# (`--as-cloud`), each scored against the part of the reference the scan saw
# (SCENE_scanned.ply, labels transferred by nearest neighbour through the run's alignment; openscene
# convention: classes absent from a scene are left out of its mean). The folder layout is
# scripts/ground_table.sh's, so either script reuses what the other has done.
# Usage: scripts/recon_segment_table.sh [OUT=ground-table-out] [SEEDS="0 1 2 3 4 5 6 7 8 9"]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-ground-table-out}
seeds=${2:-0 1 2 3 4 5 6 7 8 9}
utto=${UTTO:-build/apps/utto/utto}
generator=${GENERATOR:-2}  # SynthRooms generator version (1: the first rooms)
[[ -x $utto ]] || { echo "build utto first: cmake --build build --target utto"; exit 1; }
mkdir -p "$out"
for s in $seeds; do
  scene=$(printf 'synth_%06d' "$s")
  data="$out/data/$scene"
  [[ -f $data/${scene}_gt.ply ]] || "$utto" -q synth --generator "$generator" --seed "$s" --frames 300 --out "$out/data"
  [[ -f $out/recon_$s/mesh.ply ]] || "$utto" -q reconstruct --input "$data" --out "$out/recon_$s" --gt
  for mode in backbone utto cloud; do
    seg="$out/seg_${mode}_$s"
    flags=()
    [[ $mode == backbone ]] && flags=(--no-utto)
    [[ $mode == cloud ]] && flags=(--as-cloud)
    [[ -f $seg/labels.ply ]] || "$utto" -q segment --scene "$out/recon_$s/mesh.ply" --classes scannet20 "${flags[@]}" --out "$seg"
    "$utto" -q eval --pred "$seg/labels.ply" --gt "$data/${scene}_scanned.ply" --labelset scannet20 \
      --convention openscene --align run --out "$seg/metrics_scanned_openscene.json"
  done
done
/usr/bin/python3 - "$out" $seeds <<'PY' | tee "$out/recon_segment_table.md"
import json, pathlib, sys
out, seeds = pathlib.Path(sys.argv[1]), sys.argv[2:]
def m(mode, s):
    return json.loads((out / f"seg_{mode}_{s}" / "metrics_scanned_openscene.json").read_text())
print("| seed | backbone mIoU | backbone mAcc | + UTTO mIoU | + UTTO mAcc | + UTTO, as a point cloud: mIoU | mAcc |")
print("|---|---:|---:|---:|---:|---:|---:|")
sums = [0.0] * 6
for s in seeds:
    row = [100 * m(mode, s)[k] for mode in ("backbone", "utto", "cloud") for k in ("miou", "macc")]
    sums = [a + b for a, b in zip(sums, row)]
    print(f"| {s} | " + " | ".join(f"{v:.1f}" for v in row) + " |")
print(f"| mean of {len(seeds)} | " + " | ".join(f"{v / len(seeds):.1f}" for v in sums) + " |")
PY
