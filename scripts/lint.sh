#!/usr/bin/env bash
# Runs clang-tidy with the committed .clang-tidy (bugprone, performance, concurrency; findings are
# errors) over the project's C++ sources that changed since BASE, or over all of them.
# Usage: scripts/lint.sh [--all | BASE]   (needs build/compile_commands.json: scripts/test.sh)
#   BASE defaults to the last commit more than a day older than HEAD (the recent changes).
#   UTTO_TIDY_BUDGET=SECONDS stops starting new files after that long (default: no limit) and
#   says how many were left unchecked.
set -euo pipefail
cd "$(dirname "$0")/.."
[[ -f build/compile_commands.json ]] || { echo "lint: build/compile_commands.json missing (configure build/ first)" >&2; exit 1; }
if [[ ${1:-} == --all ]]; then
  mapfile -t files < <(git ls-files -- 'src/*.cpp' 'apps/*.cpp')
else
  day_before=$(($(git log -1 --format=%ct HEAD) - 86400))
  base=${1:-$(git rev-list -1 --before="$day_before +0000" HEAD)}
  [[ -n $base ]] || base=$(git rev-list --max-parents=0 HEAD | tail -n 1)
  mapfile -t files < <(git diff --name-only --diff-filter=d "$base" HEAD -- 'src/*.cpp' 'apps/*.cpp')
fi
((${#files[@]})) || { echo "lint: no changed sources"; exit 0; }
budget=${UTTO_TIDY_BUDGET:-0}
start=$SECONDS
failed=0 checked=0
for f in "${files[@]}"; do
  if ((budget > 0 && SECONDS - start > budget)); then break; fi
  if ! clang-tidy -p build --quiet --warnings-as-errors='*' --extra-arg=-Wno-unknown-warning-option "$f" \
      2>/dev/null; then
    failed=1
  fi
  checked=$((checked + 1))
done
echo "lint: clang-tidy checked $checked of ${#files[@]} files in $((SECONDS - start)) s"
exit $failed
