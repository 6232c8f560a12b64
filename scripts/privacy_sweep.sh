#!/usr/bin/env bash
# The relief sweep (docs/privacy.md): where a depth camera starts to read embossed text, for
# capitals of 1-10 cm, reliefs of 0-20 mm and distances of 0.5-3 m under SynthRooms' depth-noise
# model, read by Tesseract at confidence 0.95 and, as a looser attacker, at any confidence.
#   scripts/privacy_sweep.sh OUT
set -euo pipefail
out=${1:?usage: scripts/privacy_sweep.sh OUT}
root=$(cd "$(dirname "$0")/.." && pwd)
utto=${UTTO:-$root/build/apps/utto/utto}
for conf in 0.95 0; do
  [[ -d "$out/confidence_$conf" ]] ||
    "$utto" --quiet privacy-sweep --min-confidence "$conf" --out "$out/confidence_$conf"
  echo "## Confidence >= $conf"
  echo
  cat "$out/confidence_$conf/table.md"
  echo
done
