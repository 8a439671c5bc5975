#!/usr/bin/env bash
# Replay tests (ctest): the stored capture of a simulated user test replays exactly (each operator
# driven by its recorded invocations) and as a system; a changed parameter makes both fail with the
# first difference named; a capture without outputs, or without invocation logs, is refused; two
# replays give the same outputs; 5 captures made live (threaded, steady clock) beside a CPU load
# replay exactly, with no time tolerance; and HuPBA sequence 10, captured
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
check "the stored capture replays exactly: each operator driven by its recorded invocations" \
  '[ $rc -eq 0 ] && grep -q "^exact replay of .*7 operators driven by their [0-9]* recorded invocations" "$tmp/r.txt" && grep -q "^identical" "$tmp/r.txt"'
check "every output topic is compared" 'grep -q "robot.commands" "$tmp/r.txt" && grep -q "dialogue.decisions" "$tmp/r.txt"'
check "the JSON says so" 'grep -q "\"mode\": *\"exact\"" "$tmp/r.json" && grep -q "\"first_difference\": *null" "$tmp/r.json"'
"$deixis" inspect "$here/sim_short.mcap" --topic invocations/dialogue >"$tmp/log.jsonl"; rc=$?
check "an operator's invocation log reads as JSON, beginning with its Open" \
  '[ $rc -eq 0 ] && head -1 "$tmp/log.jsonl" | grep -q "^{\"batch\":0,\"invocations\":\[{\"kind\":\"open\"" && grep -q "\"kind\":\"close\"" "$tmp/log.jsonl"'
"$deixis" replay "$here/sim_short.mcap" "$here/sim_short.yaml" --system >"$tmp/sys.txt"; rc=$?
tail -1 "$tmp/sys.txt"
check "and replays identically as a system (sources re-driven, the graph scheduled afresh)" \
  '[ $rc -eq 0 ] && grep -q "^system replay of" "$tmp/sys.txt" && grep -q "^identical" "$tmp/sys.txt"'

"$deixis" replay "$here/sim_short.mcap" "$here/changed_param.yaml" >"$tmp/c.txt"; rc=$?
tail -1 "$tmp/c.txt"
check "a changed parameter fails the exact replay" '[ $rc -eq 1 ]'
check "naming the first difference: operator, topic, seq, field, both values, and the invocation" \
  'grep -q "DIFFERENT: operator pointing, topic pointing.target, message seq 0 (#0), field target.x: capture .*, replay .*; made by invocation #[0-9]* (input features: message #[0-9]* of topic features, at [0-9.]* s)" "$tmp/c.txt"'
"$deixis" replay "$here/sim_short.mcap" "$here/changed_param.yaml" --system >"$tmp/cs.txt"; rc=$?
check "and the system replay" \
  '[ $rc -eq 1 ] && grep -q "DIFFERENT: topic pointing.target, message seq 0 (#0), field target.x: capture .*, replay " "$tmp/cs.txt"'

# A capture of the sources alone has none of the graph's outputs: replaying it compares nothing,
# which must fail and name the topics it lacks (it printed "0 outputs compared ... identical").
printf 'extends: %s\nname: only_sources\nrecord: {topics: [body, depth, audio, sim.truth], out: %s}\n' \
  "$here/sim_short.yaml" "$tmp/sources.mcap" >"$tmp/only_sources.yaml"
"$deixis" run "$tmp/only_sources.yaml" --fast >/dev/null 2>&1
for how in "" --system; do
  "$deixis" replay "$tmp/sources.mcap" "$here/sim_short.yaml" $how >"$tmp/s.txt" 2>&1; rc=$?
  tail -1 "$tmp/s.txt"
  check "a capture without the graph's outputs fails the replay ${how:-(exact)}, naming what it lacks" \
    '[ $rc -eq 1 ] && grep -q "no channel for 11 of the topics this profile produces (.*robot.commands" "$tmp/s.txt" && ! grep -q "^identical" "$tmp/s.txt"'
done

# A capture without invocation logs (an old one, or `record: {invocations: false}`): the exact
# replay refuses it and says what to do; the system replay still runs.
printf 'extends: %s\nname: no_logs\nrecord: {invocations: false, out: %s}\n' "$here/sim_short.yaml" "$tmp/nologs.mcap" >"$tmp/nologs.yaml"
"$deixis" run "$tmp/nologs.yaml" --fast >/dev/null 2>&1
"$deixis" replay "$tmp/nologs.mcap" "$here/sim_short.yaml" >"$tmp/n.txt" 2>&1; rc=$?
tail -1 "$tmp/n.txt"
check "a capture without invocation logs is refused by the exact replay, with what to do" \
  '[ $rc -eq 1 ] && grep -q "has no invocation logs .*exact replay is impossible; .deixis replay --system." "$tmp/n.txt"'
"$deixis" replay "$tmp/nologs.mcap" "$here/sim_short.yaml" --system >"$tmp/ns.txt" 2>&1; rc=$?
check "and replays as a system" '[ $rc -eq 0 ] && grep -q "^identical" "$tmp/ns.txt"'

cp "$here/sim_short.mcap" "$tmp/a.mcap"; cp "$here/sim_short.mcap" "$tmp/b.mcap"
"$deixis" replay "$tmp/a.mcap" "$here/sim_short.yaml" --update >/dev/null
"$deixis" replay "$tmp/b.mcap" "$here/sim_short.yaml" --update >/dev/null
check "two replays give byte-identical outputs" 'cmp -s "$tmp/a.mcap" "$tmp/b.mcap"'
"$deixis" replay "$tmp/a.mcap" "$here/sim_short.yaml" >/dev/null; rc=$?
check "and an updated capture replays exactly" '[ $rc -eq 0 ]'

# Live, threaded, on the steady clock, with two busy loops beside it for the length of each
# capture (this machine has two cores): each of 5 captures replays exactly, no time tolerance.
busy() { local end=$((SECONDS + $1)); while [ $SECONDS -lt $end ]; do :; done; }
identical=0
for i in 1 2 3 4 5; do
  busy 13 & b1=$!; busy 13 & b2=$!
  "$deixis" record "$here/sim_short.yaml" --duration 12 --out "$tmp/live$i.mcap" >"$tmp/live$i.txt" 2>&1; rc=$?
  wait $b1 $b2
  if [ $rc -ne 0 ] || ! grep -q "^captured" "$tmp/live$i.txt"; then echo "live capture $i failed:"; tail -3 "$tmp/live$i.txt"; continue; fi
  "$deixis" replay "$tmp/live$i.mcap" "$here/sim_short.yaml" >"$tmp/lr$i.txt" 2>&1 && grep -q "^identical" "$tmp/lr$i.txt" && identical=$((identical + 1))
  echo "live capture $i under load: $(tail -1 "$tmp/lr$i.txt") ($(grep -o 'log [0-9]* bytes' "$tmp/lr$i.txt"), $(grep -o '[0-9]*x real time' "$tmp/lr$i.txt"))"
done
check "5 of 5 live threaded captures made under load replay exactly (got $identical)" '[ $identical -eq 5 ]'
"$deixis" replay "$tmp/live1.mcap" "$here/sim_short.yaml" --system >"$tmp/ls.txt" 2>&1
echo "system replay of live capture 1 (figures, not a check): $(head -1 "$tmp/ls.txt" | sed 's/.*; masked: header.trace; //') -> $(tail -1 "$tmp/ls.txt")"

if [ -f "$data/hr2i_hupba/HuPBA_seqs10.csv" ]; then
  "$deixis" record "$src/profiles/recording.yaml" --fast --out "$tmp/hupba.mcap" >/dev/null; rc=$?
  check "HuPBA sequence 10 is captured" '[ $rc -eq 0 ]'
  "$deixis" replay "$tmp/hupba.mcap" "$src/profiles/recording.yaml" >"$tmp/h.txt"; rc=$?
  check "and replays exactly" '[ $rc -eq 0 ] && grep -q "^identical" "$tmp/h.txt"'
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
