#!/usr/bin/env bash
# @mcap/core (installed by deploy/install-deps.sh into build/node) reads the project's captures:
# the stored one, and one written now, whole and cut off.
set -u
deixis="$1"; src="$2"; node_dir="$3"
if ! command -v node >/dev/null || [ ! -d "$node_dir/node_modules/@mcap/core" ]; then
  echo "skip: Node.js or @mcap/core is not installed (deploy/install-deps.sh installs them into $node_dir)"
  exit 77
fi
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
run_check() {
  "$deixis" inspect "$1" --json "$tmp/expected.json" >/dev/null || { echo "FAIL deixis inspect $1"; fail=1; return; }
  if DEIXIS_NODE_DIR="$node_dir" node "$src/tests/capture/mcap_core_check.mjs" "$1" "$tmp/expected.json"; then
    echo "ok   @mcap/core agrees on $1"
  else
    echo "FAIL @mcap/core disagrees on $1"; fail=1
  fi
}
run_check "$src/tests/replay/sim_short.mcap"
if [ -d "$src/../shared/data/hr2i_hupba" ]; then
  "$deixis" record "$src/profiles/recording.yaml" --fast --out "$tmp/hupba.mcap" >/dev/null && run_check "$tmp/hupba.mcap"
fi
exit $fail
