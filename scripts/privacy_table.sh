#!/usr/bin/env bash
# The privacy audit on text-bearing validation rooms: `utto synth --text-items 5 --audit-rgb`
# (flat print unless RELIEF_MM is set), `utto reconstruct` of each scan, `utto privacy --recon`,
# then the counts summed over the rooms (exact recoveries, reference strings), the character
# similarities averaged over all reference strings and the colour answers pooled over the seen
# items of all rooms (macro-averaged over the colours).
#   [ENGINE=tesseract|ppocr] scripts/privacy_table.sh OUT [FIRST_SEED=0] [COUNT=10]
# (the audits go to OUT/privacy, or OUT/privacy_ENGINE for another engine than Tesseract)
set -euo pipefail
out=${1:?usage: scripts/privacy_table.sh OUT [FIRST_SEED] [COUNT]}
first=${2:-0}
count=${3:-10}
relief=${RELIEF_MM:-0}
engine=${ENGINE:-tesseract}
audits=privacy
[[ $engine == tesseract ]] || audits=privacy_$engine
root=$(cd "$(dirname "$0")/.." && pwd)
utto=${UTTO:-$root/build/apps/utto/utto}
generator=${GENERATOR:-2}  # SynthRooms generator version (1: the first rooms)
mkdir -p "$out"
for ((s = first; s < first + count; ++s)); do
  name=$(printf 'synth_%06d' "$s")
  [[ -d "$out/scenes/$name" ]] ||
    "$utto" --quiet synth --generator "$generator" --out "$out/scenes.tmp" --seed "$s" --frames 300 --text-items 5 \
      --text-relief "$relief" --audit-rgb
  if [[ -d "$out/scenes.tmp/$name" ]]; then
    mkdir -p "$out/scenes"
    mv "$out/scenes.tmp/$name" "$out/scenes/$name"
    rm -rf "$out/scenes.tmp"
  fi
  [[ -d "$out/recon/$name" ]] ||
    "$utto" --quiet reconstruct --input "$out/scenes/$name" --out "$out/recon/$name"
  [[ -d "$out/$audits/$name" ]] ||
    "$utto" --quiet privacy --scene "$out/scenes/$name" --recon "$out/recon/$name" \
      --engine "$engine" --out "$out/$audits/$name" 2> /dev/null
done
/usr/bin/python3 - "$out" "$first" "$count" "$audits" << 'PY'
import json, sys
out, first, count, audits = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
rows, items, seen = {}, 0, 0
for s in range(first, first + count):
    d = json.load(open(f"{out}/{audits}/synth_{s:06d}/privacy.json"))
    items += d["items"]; seen += d["seen_items"]
    for name, m in d["modalities"].items():
        r = rows.setdefault(name, {"exact": 0, "strings": 0, "sim": 0.0, "shuf": 0.0, "colours": {}})
        r["exact"] += m["exact"]; r["strings"] += m["strings"]
        r["sim"] += m["char_similarity"] * m["strings"]
        r["shuf"] += m["char_similarity_shuffled"] * m["strings"]
    for item in d["per_item"]:
        for name, m in item["modalities"].items():
            hit = rows[name]["colours"].setdefault(item["colour"], [0, 0])
            hit[0] += m["colour_answer"] == item["colour"]; hit[1] += 1
lines = [f"Rooms {first}-{first + count - 1}: {seen} of {items} text items seen by the scans.", "",
         "| Modality | Exact | Char. sim. | Shuffled char. sim. | Attribute macro acc. |",
         "|---|---|---|---|---|"]
for name, r in rows.items():
    n = max(r["strings"], 1)
    macro = sum(h[0] / h[1] for h in r["colours"].values()) / max(len(r["colours"]), 1)
    lines.append(f"| {name} | {r['exact']}/{r['strings']} ({100 * r['exact'] / n:.1f}%) | "
                 f"{100 * r['sim'] / n:.1f}% | {100 * r['shuf'] / n:.1f}% | {100 * macro:.1f}% |")
text = "\n".join(lines) + "\n"
open(f"{out}/table_{audits}.md", "w").write(text)
print(text, end="")
PY
