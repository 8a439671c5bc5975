#!/usr/bin/env bash
# A recording fed live through the tracker bridge gives the gestures it gives read from the file.
# A separate process (replay_tracker, C, linked with libdeixis_tracker alone) plays the recording
# as a live tracker would, by its own frame times (4 times faster than real time), into
# profiles/tracker.yaml's `source: external` over DDS; the same file through `source: recording`
# is the reference. Every gesture (kind, arm, first and last frame) must be the same, in the same
# order, and there must be some.
# Usage: live_bridge_test.sh DEIXIS SOURCE_DIR REPLAY_TRACKER FORMAT FILE DOMAIN
set -euo pipefail
deixis="$1" src="$2" tracker="$3" format="$4" file="$5" domain="$6"
if [ ! -f "$file" ]; then
  echo "SKIPPED: $file is not here (../shared/data)"
  exit 77
fi
work=$(mktemp -d)
pid=""
cleanup() {
  [ -n "$pid" ] && kill "$pid" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
system="live_bridge_${format}_$$"
# UTKinect keeps only frames with a skeleton: its rows pause for up to 10 s (298 frame numbers),
# which its reader interpolates over; so does the live stream here, to be comparable.
gap=1000
[ "$format" = utkinect ] && gap=11000

cat >"$work/read.yaml" <<EOF
extends: $src/profiles/recording.yaml
name: read
operators:
  ingest:
    params: {source: recording, path: $file}
EOF
cat >"$work/live.yaml" <<EOF
extends: $src/profiles/tracker.yaml
name: live
operators:
  ingest:
    params: {max_gap_ms: $gap}
deadlines:
  end_to_end:
    - {name: feed_to_features, from: tracker.body, to: features, budget_ms: 1}
transport: {domain: $domain, system: $system, shared_memory: false}
EOF

gestures() { grep -E 'frames [0-9]+-[0-9]+' "$1" | sed -E 's/^ *-?[0-9.]+ s  //' || true; }

"$deixis" run "$work/read.yaml" --fast >"$work/read.txt" 2>"$work/read.err" || {
  cat "$work/read.err"
  exit 1
}
gestures "$work/read.txt" >"$work/read.g"

"$deixis" run "$work/live.yaml" --report "$work/live.json" >"$work/live.txt" 2>"$work/live.err" &
pid=$!
"$tracker" --format "$format" "$file" --domain "$domain" --system "$system" --speed 4 \
  --wait-ms 30000 || {
  echo "FAILED: the tracker stand-in did not play the recording"
  cat "$work/live.err"
  exit 1
}
sleep 1.5  # the last frames through the graph
kill -INT "$pid"
wait "$pid" || {
  echo "FAILED: deixis run exited $?"
  cat "$work/live.err"
  exit 1
}
pid=""
gestures "$work/live.txt" >"$work/live.g"

n=$(wc -l <"$work/read.g")
echo "read from the file: $n gestures; fed live: $(wc -l <"$work/live.g")"
if [ "$n" -eq 0 ]; then
  echo "FAILED: the recording gave no gesture to compare"
  exit 1
fi
if ! diff "$work/read.g" "$work/live.g"; then
  echo "FAILED: the live feed's gestures differ from the file's (< read, > live)"
  exit 1
fi
python3 - "$work/live.json" <<'EOF'
import json, sys
r = json.load(open(sys.argv[1]))
e = r["end_to_end"]["feed_to_features"]
t = r["topics"]
print(f"feed -> features: {e['count']} frames, p50 {e['p50_ms']:.3f} ms, p99 {e['p99_ms']:.3f} ms, "
      f"max {e['max_ms']:.3f} ms; tracker.body {t['tracker.body']['messages']} messages, "
      f"{t['tracker.body']['drops']} dropped; body {t['body']['messages']}")
dropped = {k: v["drops"] for k, v in list(t.items()) + list(r["operators"].items()) if v.get("drops")}
dropped.pop("health.deadlines", None); dropped.pop("health.events", None)
if dropped:
    sys.exit(f"FAILED: frames were dropped: {dropped}")
EOF
echo "PASSED: the same $n gestures, read and fed live"
