#!/usr/bin/env bash
# docs/operators.md is what `deixis describe --markdown` writes from the operators' contracts: the
# reference of every operator's ports and parameters cannot drift from the code.
set -euo pipefail
deixis="$1" root="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$deixis" describe --markdown "$tmp/operators.md" >/dev/null
[ -s "$tmp/operators.md" ] || { echo "FAIL: deixis describe --markdown wrote nothing"; exit 1; }
n=$(grep -c '^## ' "$tmp/operators.md")
[ "$n" -ge 8 ] || { echo "FAIL: only $n operators described"; exit 1; }
if ! diff -u "$root/docs/operators.md" "$tmp/operators.md"; then
  echo "FAIL: docs/operators.md differs from the contracts: run"
  echo "  build/deploy/deixis describe --markdown docs/operators.md"
  exit 1
fi
echo "ok: docs/operators.md matches the contracts of $n operators"
