#!/usr/bin/env bash
# The exact-word rate and mean character similarity of an OCR engine on the word crops of
# ../shared/data/ocr/mmocr/rec_toy (ICDAR 2015 incidental scene text; label.txt: "file word").
# Usage: scripts/ocr_word_rate.sh [ENGINE=tesseract] [DATA=../shared/data]
set -euo pipefail
cd "$(dirname "$0")/.."
engine=${1:-tesseract}
data=${2:-${UTTO_DATA_DIR:-../shared/data}}
crops=$data/ocr/mmocr/rec_toy
utto=${UTTO:-build/apps/utto/utto}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
while read -r file word; do
  "$utto" --quiet ocr --image "$crops/imgs/$file" --engine "$engine" --layout word \
    --min-confidence 0 --out "$work/$file.json"
  printf '%s\t%s\t%s\n' "$file" "$word" "$work/$file.json"
done < "$crops/label.txt" > "$work/list.tsv"
/usr/bin/python3 - "$work/list.tsv" "$engine" <<'PY'
import json, sys

def levenshtein(a, b):
    row = list(range(len(b) + 1))
    for i, x in enumerate(a, 1):
        diagonal, row[0] = row[0], i
        for j, y in enumerate(b, 1):
            diagonal, row[j] = row[j], min(row[j] + 1, row[j - 1] + 1, diagonal + (x != y))
    return row[len(b)]

rows, exact, similarity = [], 0, 0.0
for line in open(sys.argv[1], encoding="utf-8"):
    file, word, path = line.rstrip("\n").split("\t")
    got = " ".join(" ".join(l["text"].split()) for l in json.load(open(path))["lines"])
    d = levenshtein(word, got)
    s = 1.0 if not word and not got else 1.0 - 2.0 * d / (len(word) + len(got) + d)
    exact += got == word
    similarity += s
    rows.append(f"{file}\t{word}\t{got}\t{s:.3f}")
print("\n".join(rows))
n = len(rows)
print(f"{sys.argv[2]}: exact words {exact}/{n} ({100.0 * exact / n:.0f}%), "
      f"mean character similarity {similarity / n:.3f}")
PY
