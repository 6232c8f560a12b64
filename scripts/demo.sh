#!/usr/bin/env bash
# The utto demo: builds if needed, synthesises a labelled validation room from a seed (a 60-frame
# depth sequence + its reference mesh, ScanNet export layout), segments the reference mesh's
# geometry with the built-in frozen models twice (backbone only: --no-utto; and with UTTO),
# evaluates both against the room's ground truth (ScanNet20, scannet convention) and prints
# backbone-only vs UTTO mIoU/mAcc and where the PLY/PNG outputs are. Nothing but geometry reaches
# the segmentation: the _gt.ply labels are read only by `utto eval`.
# Usage: scripts/demo.sh [SEED]   (default 7, a validation seed never used in training)
set -euo pipefail
cd "$(dirname "$0")/.."
seed=${1:-7}
if [[ ! -f build/build.ninja ]]; then
  ./scripts/install-deps.sh
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
fi
cmake --build build --target utto  # a no-op when it is up to date
utto=${UTTO:-build/apps/utto/utto}
generator=${GENERATOR:-2}  # SynthRooms generator version (1: the first rooms)
out=demo-out
scene=$(printf 'synth_%06d' "$seed")
gt="$out/$scene/${scene}_gt.ply"
rm -rf "$out/$scene" "$out/segment_backbone" "$out/segment_utto"
"$utto" synth --generator "$generator" --seed "$seed" --frames 60 --out "$out"
echo
echo "demo: synthetic scene (seed $seed) in $out/$scene/"
echo "  depth frames     $out/$scene/depth/0.png .. 59.png   (uint16, millimetres, 0 = invalid)"
echo "  camera poses     $out/$scene/pose/0.txt .. 59.txt    (4x4 camera-to-world, OpenCV axes)"
echo "  reference mesh   $gt   (per-vertex NYU40 'label' and 'instance')"
echo

# Backbone only (the paper's baseline), then UTTO, both with the built-in models.
if ! "$utto" segment --scene "$gt" --classes scannet20 --out "$out/segment_backbone" --no-utto \
      > "$out/segment_backbone.log" 2>&1; then
  echo "demo: utto segment with the built-in models failed:"
  sed 's/^/  /' "$out/segment_backbone.log"
  exit 1
fi
"$utto" segment --scene "$gt" --classes scannet20 --out "$out/segment_utto"
for m in backbone utto; do
  "$utto" eval --pred "$out/segment_$m/labels.ply" --gt "$gt" --labelset scannet20 \
    --out "$out/segment_$m/metrics.json"
done
metric() { /usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print('%.1f' % (100*d[sys.argv[2]]))" "$1" "$2"; }
echo
echo "demo: ScanNet20 on $scene (scannet convention)"
printf '  %-22s %6s %6s\n' method mIoU mAcc
printf '  %-22s %6s %6s\n' "backbone only" "$(metric $out/segment_backbone/metrics.json miou)" "$(metric $out/segment_backbone/metrics.json macc)"
printf '  %-22s %6s %6s\n' "backbone + UTTO" "$(metric $out/segment_utto/metrics.json miou)" "$(metric $out/segment_utto/metrics.json macc)"
echo
for m in backbone utto; do
  echo "  $out/segment_$m/labels.ply            per-vertex label (NYU40 ids), confidence, uncertainty"
  echo "  $out/segment_$m/labels_palette.ply    label colours;  uncertainty.ply: turbo colormap of u"
  echo "  $out/segment_$m/labels_top.png        top-down render; uncertainty_top.png likewise"
  echo "  $out/segment_$m/run.json, metrics.json"
done
