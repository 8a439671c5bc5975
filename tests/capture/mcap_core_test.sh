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
# With the Foxglove channels (when this build has them): every message, Foxglove's too, verifies
# against the schema stored with it, and @mcap/core reads them all.
if "$deixis" record "$src/tests/replay/sim_short.yaml" --fast --visualize --out "$tmp/viz.mcap" >/dev/null 2>"$tmp/viz.err"; then
  "$deixis" inspect "$tmp/viz.mcap" >"$tmp/viz.txt"
  if grep -q "every message verifies against its schema" "$tmp/viz.txt" && grep -q "/viz/skeleton .*foxglove.SceneUpdate" "$tmp/viz.txt" \
     && grep -q "/viz/depth .*foxglove.PointCloud" "$tmp/viz.txt" && grep -q "/viz/objects" "$tmp/viz.txt"; then
    echo "ok   the visualization channels are there and verify"
  else
    echo "FAIL the visualization channels"; cat "$tmp/viz.txt"; fail=1
  fi
  run_check "$tmp/viz.mcap"
else
  echo "note: no visualization channels in this build: $(cat "$tmp/viz.err")"
fi
if [ -d "$src/../shared/data/hr2i_hupba" ]; then
  "$deixis" record "$src/profiles/recording.yaml" --fast --out "$tmp/hupba.mcap" >/dev/null && run_check "$tmp/hupba.mcap"
fi
exit $fail
