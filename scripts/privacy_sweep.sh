#!/usr/bin/env bash
# The relief sweep (docs/privacy.md): where a depth camera starts to read embossed text, for
# capitals of 1-10 cm, reliefs of 0-20 mm and distances of 0.5-3 m under SynthRooms' depth-noise
# model, read at confidence 0.95 and, as a looser attacker, at any confidence.
#   [ENGINE=tesseract|ppocr] scripts/privacy_sweep.sh OUT
set -euo pipefail
out=${1:?usage: scripts/privacy_sweep.sh OUT}
root=$(cd "$(dirname "$0")/.." && pwd)
utto=${UTTO:-$root/build/apps/utto/utto}
engine=${ENGINE:-tesseract}
for conf in 0.95 0; do
  dir=$out/${engine}_confidence_$conf
  [[ -d "$dir" ]] ||
    "$utto" --quiet privacy-sweep --engine "$engine" --min-confidence "$conf" --out "$dir"
  echo "## $engine, confidence >= $conf"
  echo
  cat "$dir/table.md"
  echo
done
