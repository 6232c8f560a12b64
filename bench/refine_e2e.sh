#!/usr/bin/env bash
# End to end at a chosen size: tta-plan, the toy external backbone (examples/toy_backbone.py, d = 768)
# on every view, text embeddings from the built-in encoder, then refine. Prints the refine summary.
# Usage: bench/refine_e2e.sh [VERTICES=150000] [WORKDIR=/tmp/utto-e2e]
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-150000}
work=${2:-/tmp/utto-e2e}
utto=build/apps/utto/utto
rm -rf "$work" && mkdir -p "$work"
build/bench/make_planted_scene "$n" "$work/scene.ply"
"$utto" tta-plan --scene "$work/scene.ply" --out "$work/plan" --views 8
printf '%s\n' 0 1 2 3 4 5 6 7 | xargs -P 2 -I{} \
  /usr/bin/python3 examples/toy_backbone.py "$work/plan/view_{}.ply" "$work/plan/view_{}.npy" --dim 768
classes="wall,floor,cabinet,bed,chair,sofa,table,door,window,bookshelf,picture,counter,desk,curtain,refrigerator,shower curtain,toilet,sink,bathtub,otherfurniture"
echo "$classes" | tr ',' '\n' > "$work/classes.txt"
# A 768-d text table: the toy backbone is not in any text space, so random unit prototypes stand in.
/usr/bin/python3 -c "import numpy as np; np.save('$work/text.npy', np.random.default_rng(1).standard_normal((20, 768)).astype(np.float32))"
"$utto" refine --scene "$work/scene.ply" --plan "$work/plan/plan.json" --features "$work/plan/view_{m}.npy" \
  --text "$work/text.npy" --classes "$work/classes.txt" --out "$work/out"
ls -la "$work/out"
