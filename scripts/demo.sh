#!/usr/bin/env bash
# The utto demo: builds if needed, then generates a labelled synthetic room from a seed and a
# 60-frame depth sequence of it (ScanNet export layout) into demo-out/, and prints where
# everything is. No scene file is committed: the scene is a pure function of the seed.
# Usage: scripts/demo.sh [SEED]   (default 7)
set -euo pipefail
cd "$(dirname "$0")/.."
seed=${1:-7}
if [[ ! -f build/build.ninja ]]; then
  ./scripts/install-deps.sh
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
fi
cmake --build build  # a no-op when everything is up to date
utto=build/apps/utto/utto
out=demo-out
scene=$(printf 'synth_%06d' "$seed")
rm -rf "$out/$scene"
"$utto" synth --seed "$seed" --frames 60 --out "$out"
echo
echo "demo: synthetic scene (seed $seed) in $out/$scene/"
echo "  depth frames     $out/$scene/depth/0.png .. 59.png   (uint16, millimetres, 0 = invalid)"
echo "  camera poses     $out/$scene/pose/0.txt .. 59.txt    (4x4 camera-to-world, OpenCV axes)"
echo "  intrinsics       $out/$scene/intrinsic/intrinsic_depth.txt"
echo "  reference mesh   $out/$scene/${scene}_gt.ply   (per-vertex NYU40 'label' and 'instance')"
echo "  scene record     $out/$scene/scene.json              (room type, objects, sensor and noise model)"
echo "  run record       $out/synth_run.json"
