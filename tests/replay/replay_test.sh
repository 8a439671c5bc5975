#!/usr/bin/env bash
# Replay tests (ctest): the stored capture of a simulated user test replays identically; a changed
# parameter makes it fail with the first difference named; two replays give the same outputs; a
# capture made live (threaded, steady clock) replays identically; and HuPBA sequence 10, captured
# here from ../shared/data (its terms keep it out of the project), gives the gesture events in
# tests/replay/hupba_seq10_events.txt (derived figures, not the data).
set -u
deixis="$1"; src="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0; skipped=0
check() { if eval "$2"; then echo "ok   $1"; else echo "FAIL $1"; fail=1; fi; }
here="$src/tests/replay"
data="$src/../shared/data"

if [ ! -d "$data/hr2i_extras" ]; then
  echo "skip: ../shared/data is not here (the gesture models are rebuilt from it)"
  exit 77
fi

"$deixis" replay "$here/sim_short.mcap" "$here/sim_short.yaml" --json "$tmp/r.json" >"$tmp/r.txt"; rc=$?
cat "$tmp/r.txt"
check "the stored capture replays identically" '[ $rc -eq 0 ] && grep -q "^identical" "$tmp/r.txt"'
check "every output topic is compared" 'grep -q "robot.commands" "$tmp/r.txt" && grep -q "dialogue.decisions" "$tmp/r.txt"'

"$deixis" replay "$here/sim_short.mcap" "$here/changed_param.yaml" >"$tmp/c.txt"; rc=$?
tail -1 "$tmp/c.txt"
check "a changed parameter fails the replay" '[ $rc -eq 1 ]'
check "naming the first difference: topic, seq, field, both values" \
  'grep -q "DIFFERENT: topic pointing.target, message seq 0 (#0), field target.x: capture .*, replay " "$tmp/c.txt"'

# A capture of the sources alone has none of the graph's outputs: replaying it compares nothing,
# which must fail and name the topics it lacks (it printed "0 outputs compared ... identical").
printf 'extends: %s\nname: only_sources\nrecord: {topics: [body, depth, audio, sim.truth], out: %s}\n' \
  "$here/sim_short.yaml" "$tmp/sources.mcap" >"$tmp/only_sources.yaml"
"$deixis" run "$tmp/only_sources.yaml" --fast >/dev/null 2>&1
"$deixis" replay "$tmp/sources.mcap" "$here/sim_short.yaml" >"$tmp/s.txt" 2>&1; rc=$?
tail -1 "$tmp/s.txt"
check "a capture without the graph's outputs fails the replay, naming what it lacks" \
  '[ $rc -eq 1 ] && grep -q "no channel for 11 of the topics this profile produces (.*robot.commands" "$tmp/s.txt" && ! grep -q "^identical" "$tmp/s.txt"'

cp "$here/sim_short.mcap" "$tmp/a.mcap"; cp "$here/sim_short.mcap" "$tmp/b.mcap"
"$deixis" replay "$tmp/a.mcap" "$here/sim_short.yaml" --update >/dev/null
"$deixis" replay "$tmp/b.mcap" "$here/sim_short.yaml" --update >/dev/null
check "two replays give byte-identical outputs" 'cmp -s "$tmp/a.mcap" "$tmp/b.mcap"'
"$deixis" replay "$tmp/a.mcap" "$here/sim_short.yaml" >/dev/null; rc=$?
check "and an updated capture replays identically" '[ $rc -eq 0 ]'

"$deixis" record "$here/sim_short.yaml" --duration 12 --out "$tmp/live.mcap" >"$tmp/live.txt" 2>&1; rc=$?
check "a live capture is made (threaded executor, steady clock)" '[ $rc -eq 0 ] && grep -q "^captured" "$tmp/live.txt"'
"$deixis" replay "$tmp/live.mcap" "$here/sim_short.yaml" >"$tmp/lr.txt"; rc=$?
tail -1 "$tmp/lr.txt"
check "and replays identically on the virtual clock" '[ $rc -eq 0 ] && grep -q "^identical" "$tmp/lr.txt"'

if [ -f "$data/hr2i_hupba/HuPBA_seqs10.csv" ]; then
  "$deixis" record "$src/profiles/recording.yaml" --fast --out "$tmp/hupba.mcap" >/dev/null; rc=$?
  check "HuPBA sequence 10 is captured" '[ $rc -eq 0 ]'
  "$deixis" replay "$tmp/hupba.mcap" "$src/profiles/recording.yaml" >"$tmp/h.txt"; rc=$?
  check "and replays identically" '[ $rc -eq 0 ] && grep -q "^identical" "$tmp/h.txt"'
  "$deixis" inspect "$tmp/hupba.mcap" --events >"$tmp/events.txt"
  check "its gesture events are the expected ones" 'diff "$here/hupba_seq10_events.txt" "$tmp/events.txt"'
else
  echo "skip HuPBA checks: ../shared/data/hr2i_hupba is not here"; skipped=1
fi
# A check that could not run makes the whole test report itself skipped (ctest SKIP_RETURN_CODE),
# never passed; a failure of a check that did run still fails it.
[ $fail -ne 0 ] && exit 1
[ $skipped -ne 0 ] && exit 77
exit 0
