#!/usr/bin/env bash
# Checks that every C++ source and header in the repository follows the committed .clang-format.
# Usage: scripts/check-format.sh [--fix]   (--fix rewrites the files in place instead)
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(git ls-files -- '*.cpp' '*.hpp' '*.h' '*.cc')
if [[ ${1:-} == --fix ]]; then
  clang-format -i "${files[@]}"
  exit 0
fi
if ! clang-format --dry-run --Werror "${files[@]}" 2>/tmp/utto-format.$$; then
  grep -E '^[^ ].*: (error|warning):' /tmp/utto-format.$$ | cut -d: -f1 | sort -u | sed 's/^/  /' >&2
  echo "check-format: the files above differ from .clang-format (scripts/check-format.sh --fix)" >&2
  rm -f /tmp/utto-format.$$
  exit 1
fi
rm -f /tmp/utto-format.$$
echo "check-format: ${#files[@]} files follow .clang-format"
