#!/usr/bin/env bash
# Every C++ source of the checkout is as clang-format (.clang-format at the top) writes it.
# Usage: check_format.sh ROOT. Exit 77 (skipped) when clang-format is not installed.
set -euo pipefail
root="$1"
cd "$root"
command -v clang-format >/dev/null || { echo "SKIP: clang-format is not installed"; exit 77; }
mapfile -t files < <(git ls-files '*.h' '*.cc' '*.cpp' 2>/dev/null | grep -v '^tests/fuzz/\(corpus\|regressions\)/' ||
                     find graph operators messages deploy tests bench -name '*.h' -o -name '*.cc')
[ ${#files[@]} -gt 0 ] || { echo "FAIL: no C++ source found under $root"; exit 1; }
# One call for all (fast); file by file only to name the ones that differ.
if clang-format --dry-run -Werror "${files[@]}" 2>/dev/null; then
  echo "check_format: ${#files[@]} files formatted"
  exit 0
fi
bad=0
for f in "${files[@]}"; do
  if ! clang-format --dry-run -Werror "$f" 2>/dev/null; then
    echo "not formatted: $f (clang-format -i $f)"
    bad=$((bad + 1))
  fi
done
[ "$bad" -eq 0 ] || { echo "check_format: $bad of ${#files[@]} files differ from clang-format $(clang-format --version | grep -o '[0-9][0-9.]*' | head -1)"; exit 1; }
echo "check_format: ${#files[@]} files formatted"
