#!/usr/bin/env bash
# tools/check_format.sh [--fix] -- every C/C++ file git tracks against .clang-format.
#   (no argument)  lists the files clang-format would change and exits 1 if there is one
#   --fix          formats them in place
# Run by `bash tools/setup.sh test` (and so by CI) before the build. The style is pinned to
# Debian 12's clang-format 14: other versions may disagree on a few constructs.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
command -v clang-format >/dev/null 2>&1 || {
  echo "check_format.sh: clang-format not found (Debian: apt-get install clang-format)" >&2
  exit 2
}
mapfile -t files < <(git ls-files -- '*.c' '*.cc' '*.cpp' '*.h' '*.hpp' ':!:tests/fuzz/corpus/**')
if [[ "${1:-}" == --fix ]]; then
  clang-format -i --style=file "${files[@]}"
  echo "formatted ${#files[@]} files"
  exit 0
fi
bad=()
for f in "${files[@]}"; do
  clang-format --style=file --dry-run --Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done
if [[ ${#bad[@]} -gt 0 ]]; then
  echo "check_format.sh: ${#bad[@]} of ${#files[@]} files are not formatted as .clang-format says:" >&2
  printf '  %s\n' "${bad[@]}" >&2
  echo "format them with: bash tools/check_format.sh --fix   (clang-format $(clang-format --version | grep -o '[0-9][0-9.]*' | head -1))" >&2
  exit 1
fi
echo "format: all ${#files[@]} C/C++ files match .clang-format"
