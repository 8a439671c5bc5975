#!/usr/bin/env bash
# The command line as a user and a script see it: exit codes, FILE:LINE errors, the run report,
# and a clean stop on SIGINT.
set -u
deixis="$1"; src="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0; skipped=0
check() { if eval "$2"; then echo "ok   $1"; else echo "FAIL $1"; fail=1; fi; }

for p in "$src"/profiles/*.yaml; do
  "$deixis" check "$p" >/dev/null 2>&1; rc=$?
  check "check $(basename "$p") exits 0" '[ $rc -eq 0 ]'
done

"$deixis" check "$src/tests/fixtures/profiles/broken/type_mismatch.yaml" 2>"$tmp/err"; rc=$?
check "check of a broken profile exits 1" '[ $rc -eq 1 ]'
check "and prints FILE:LINE: message" 'grep -q "type_mismatch.yaml:9: message-type mismatch" "$tmp/err"'

"$deixis" run 2>/dev/null; rc=$?
check "usage error exits 2" '[ $rc -eq 2 ]'

# Hostile input (issue #14): each a clear error and exit 1 or 2, never an abort, a crash or a hang.
for d in nan -5 inf 0; do
  timeout 20 "$deixis" run "$src/profiles/sim.yaml" --duration "$d" 2>"$tmp/err" >/dev/null; rc=$?
  check "run --duration $d is refused (exit 2)" '[ $rc -eq 2 ] && grep -q "a number of seconds in (0, 1e7]" "$tmp/err"'
done
timeout 20 "$deixis" check "$tmp" 2>"$tmp/err"; rc=$?
check "check of a folder exits 1 and says so" '[ $rc -eq 1 ] && grep -q "is a folder, not a profile file" "$tmp/err"'
timeout 20 "$deixis" segment "$tmp" 2>"$tmp/err"; rc=$?
check "segment of a folder exits 1 at once" '[ $rc -eq 1 ] && grep -q "is a folder, not a PCD file" "$tmp/err"'
: >"$tmp/empty.pcd"
timeout 20 "$deixis" segment "$tmp/empty.pcd" 2>"$tmp/err"; rc=$?
check "segment of an empty file exits 1" '[ $rc -eq 1 ] && grep -q "not a valid PCD file" "$tmp/err"'
timeout 60 "$deixis" record "$src/profiles/sim.yaml" --fast --duration 1 --out "$tmp/no/such/folder/c.mcap" 2>"$tmp/err" >/dev/null; rc=$?
check "record into a folder that does not exist exits 1" '[ $rc -eq 1 ] && grep -q "cannot create the capture" "$tmp/err"'

"$deixis" describe --json "$tmp/d.json" >"$tmp/d.txt"; rc=$?
check "describe exits 0" '[ $rc -eq 0 ]'
check "describe lists skeleton_features" 'grep -q "^skeleton_features" "$tmp/d.txt"'
check "describe --json has every contract" 'grep -q "\"type\": \"depth_ingest\"" "$tmp/d.json"'

if [ -d "$src/../shared/data/hr2i_hupba" ]; then
  "$deixis" run "$src/profiles/recording.yaml" --fast --report "$tmp/r.json" >"$tmp/out"; rc=$?
  check "run --fast exits 0" '[ $rc -eq 0 ]'
  check "run report counts 1036 frames" 'grep -q "\"messages\": 1036" "$tmp/r.json"'
  check "summary is printed" 'grep -q "ended: sources ended" "$tmp/out"'

  "$deixis" run "$src/profiles/sim.yaml" --fast >"$tmp/fast"; rc=$?
  check "the simulated user test on the virtual clock exits 0" '[ $rc -eq 0 ]'
  check "and ends with the object meant shown" 'grep -q "object    the right one shown" "$tmp/fast"'
  check "its timeline says what the user did" 'grep -q "user PointAt with the right arm" "$tmp/fast"'
  check "and the ground truth is written beside the run" 'grep -q "\"meant_object\": 2" "$src/out/ground_truth.json"'

  # False points in other activity are printed and in the JSON; the shipped cues of a point made
  # on purpose keep UTKinect's under 1.5 a minute (0.61 with them, 4.3 without the body still, 13
  # without any, docs/results.md).
  if [ -d "$src/../shared/data/utkinect_action3d" ]; then
    "$deixis" eval --data "$src/../shared/data/utkinect_action3d" --params "$src/profiles/gestures/people.yaml" \
      --json "$tmp/utk.json" >"$tmp/utk.txt" 2>&1; rc=$?
    check "eval prints false points a minute beside the false alarms" \
      '[ $rc -eq 0 ] && grep -q "^  utkinect .*; points [0-9.]*/min ([0-9]*)" "$tmp/utk.txt"'
    check "and the shipped parameters keep UTKinect's under 1.5 a minute of its other actions" \
      'python3 -c "import json,sys; f=json.load(open(sys.argv[1]))[\"datasets\"][\"utkinect\"][\"false_alarms\"]; sys.exit(not (f[\"minutes\"] > 8 and f[\"point_at_per_minute\"] < 1.5))" "$tmp/utk.json"'
  fi

  # A point with no wave before it: the robot asks first, the user's nod sends it off.
  sed -e '/do: wave/d' -e 's/at_s: 5.0, do: point/at_s: 2.0, do: point/' \
    "$src/profiles/scenarios/default.yaml" >"$tmp/nowave.yaml"
  printf 'extends: %s/profiles/sim.yaml\noperators:\n  ingest:\n    params: {scenario: %s, truth: %s}\n' \
    "$src" "$tmp/nowave.yaml" "$tmp/nowave_truth.json" >"$tmp/nowave_profile.yaml"
  "$deixis" run "$tmp/nowave_profile.yaml" --fast >"$tmp/nowave.txt"; rc=$?
  check "a point nobody announced with a wave is confirmed first" \
    '[ $rc -eq 0 ] && ! grep -q "user Wave" "$tmp/nowave.txt" && grep -q "robot: Say \"Shall I look over there?\"" "$tmp/nowave.txt"'
  check "and after the nod that answers it the robot drives there and shows the object" \
    'awk "/Shall I look over there/{q=1} q && /robot: DriveTo to/{d=1} d && /decision: Chosen/{c=1} END{exit !c}" "$tmp/nowave.txt" && grep -q "object    the right one shown" "$tmp/nowave.txt"'

  "$deixis" simulate --users 4 --seed 9 --out "$tmp/simu" --json "$tmp/simu.json" >"$tmp/simu.txt"; rc=$?
  check "simulate exits 0" '[ $rc -eq 0 ]'
  check "simulate prints Table 2 and Table 3" 'grep -q "^Table 2" "$tmp/simu.txt" && grep -q "^Table 3" "$tmp/simu.txt"'
  check "simulate --json has the figures" 'grep -q "\"recognition_rate\"" "$tmp/simu.json" && grep -q "\"success_rate\"" "$tmp/simu.json" && grep -q "\"disambiguation_failure\"" "$tmp/simu.json"'
  check "simulate --json has each user's outcome" '[ "$(grep -c "\"wave_style\"" "$tmp/simu.json")" -eq 4 ] && grep -q "\"dir\": \"user_003\"" "$tmp/simu.json"'
  check "each simulated user can be run again" '[ -f "$tmp/simu/user_003/profile.yaml" ] && [ -f "$tmp/simu/user_003/ground_truth.json" ]'
  "$deixis" simulate --users 3 --seed 9 --out "$tmp/simu2" --json "$tmp/simu2.json" >/dev/null
  "$deixis" simulate --users 3 --seed 9 --out "$tmp/simu3" --json "$tmp/simu3.json" >/dev/null
  check "the same seed gives the same users and outcomes" '[ -s "$tmp/simu2.json" ] && grep -q "\"successes\"" "$tmp/simu2.json" && diff <(grep -v wall_s "$tmp/simu2.json" | grep -v "\"mean\"\|\"std\"\|\"p95\"\|\"response_s\": -\?[0-9]") <(grep -v wall_s "$tmp/simu3.json" | grep -v "\"mean\"\|\"std\"\|\"p95\"\|\"response_s\": -\?[0-9]") >/dev/null'

  "$deixis" profile "$src/tests/replay/sim_short.yaml" --out "$tmp/prof" --duration 8 >"$tmp/prof.txt"; rc=$?
  check "profile exits 0 and writes its report" '[ $rc -eq 0 ] && [ -s "$tmp/prof/report.html" ] && [ -s "$tmp/prof/profile.json" ]'
  check "profile measures every operator and end-to-end latency" 'grep -q "^features " "$tmp/prof.txt" && grep -q "gesture end -> first robot command" "$tmp/prof.txt" && grep -q "\"from_origin\"" "$tmp/prof/profile.json"'
  check "the HTML report has histograms and a timeline" 'grep -q "<svg" "$tmp/prof/report.html" && grep -q "Timeline" "$tmp/prof/report.html"'
  if command -v node >/dev/null; then
    check "the trace is valid Chrome trace event JSON" 'node "$src/tests/capture/chrome_trace_check.mjs" "$tmp/prof/trace.json"'
  fi

  "$deixis" run "$src/profiles/sim.yaml" --report "$tmp/s.json" >"$tmp/sout" &
  pid=$!
  sleep 1; kill -INT $pid; wait $pid; rc=$?
  check "SIGINT stops the live run with exit 0" '[ $rc -eq 0 ]'
  check "and the report is written" 'grep -q "\"stop_reason\": \"stop requested\"" "$tmp/s.json"'
else
  echo "skip run checks: ../shared/data/hr2i_hupba is not here"; skipped=1
fi

if command -v espeak-ng >/dev/null; then
  espeak-ng -v en-us -w "$tmp/no.wav" "no"
  "$deixis" listen "$tmp/no.wav" --json "$tmp/listen.json" >"$tmp/listen.txt"; rc=$?
  check "listen hears a spoken no" '[ $rc -eq 0 ] && grep -q "no.wav: no" "$tmp/listen.txt" && grep -q "\"answer\": \"no\"" "$tmp/listen.json"'
  "$deixis" listen "$tmp/missing.wav" 2>"$tmp/listenerr"; rc=$?
  check "listen of a missing file exits 1 naming it" '[ $rc -eq 1 ] && grep -q "missing.wav" "$tmp/listenerr"'
fi

if [ -d "$src/../shared/data/mosd_tabletop" ]; then
  "$deixis" segment "$src/../shared/data/mosd_tabletop/learn5.pcd" --json "$tmp/seg.json" >"$tmp/seg.txt"; rc=$?
  check "segment of a PCD exits 0" '[ $rc -eq 0 ]'
  check "segment finds the two objects of learn5" 'grep -q "^2 clusters above it" "$tmp/seg.txt"'
  check "segment --json has the plane and clusters" 'grep -q "\"coefficients\"" "$tmp/seg.json" && grep -q "\"hull_area_m2\"" "$tmp/seg.json"'
  check "segment --json says its frame and gives each cluster's point indices, one per point, within the file" \
    'node -e "const j=JSON.parse(require(\"fs\").readFileSync(process.argv[1]));if(!/y up/.test(j.frame))process.exit(1);for(const c of j.clusters){if(c.indices.length!==c.points)process.exit(1);if(c.indices.some(i=>i<0||i>=j.width*j.height))process.exit(1)}" "$tmp/seg.json"'
  # The JSON's indices against the cloud's labels read independently of deixis (a node reader of
  # the PCD): learn17's two stacked boxes, two parts for the organized method, one merged cluster
  # (no part found) for the paper's Euclidean clustering, as segment-score counts them.
  for m in organized euclidean; do
    "$deixis" segment "$src/../shared/data/mosd_tabletop/learn17.pcd" --method $m --json "$tmp/seg17_$m.json" >/dev/null
    node "$src/tests/cli/pcd_label_roundtrip.js" "$src/../shared/data/mosd_tabletop/learn17.pcd" "$tmp/seg17_$m.json" 0 >"$tmp/rt17_$m.txt" 2>&1
  done
  check "segment --json's point indices round-trip to learn17's labelled parts (organized 2/2, euclidean 0/2)" \
    'grep -qx "2/2 parts found" "$tmp/rt17_organized.txt" && grep -qx "0/2 parts found" "$tmp/rt17_euclidean.txt"'
  "$deixis" segment "$src/../shared/data/mosd_tabletop/learn5.pcd" --method nonsense 2>"$tmp/segerr"; rc=$?
  check "segment with an unknown method is a usage error" '[ $rc -eq 2 ] && grep -q "euclidean or organized" "$tmp/segerr"'
  "$deixis" segment-score "$src/../shared/data/mosd_tabletop" --json "$tmp/score.json" >"$tmp/score.txt"; rc=$?
  check "segment-score scores both methods per category" '[ $rc -eq 0 ] && grep -q "^euclidean" "$tmp/score.txt" && grep -q "^organized" "$tmp/score.txt" && grep -q "stacked boxes" "$tmp/score.txt" && grep -q "\"found\"" "$tmp/score.json"'
  # --held-out on one scene of each category (the whole folder takes 10 s, more under ASan).
  mkdir -p "$tmp/mosd4"
  for s in learn5 learn20 learn30 learn40; do ln -s "$src/../shared/data/mosd_tabletop/$s.pcd" "$tmp/mosd4/"; done
  ln -s "$src/../shared/data/mosd_tabletop/PROVENANCE.md" "$tmp/mosd4/"
  "$deixis" segment-score "$tmp/mosd4" --method organized --held-out --json "$tmp/held.json" >"$tmp/held.txt"; rc=$?
  check "segment-score --held-out chooses the organized parameters without each scene and category" \
    '[ $rc -eq 0 ] && grep -q "without category" "$tmp/held.txt" && node -e "const h=JSON.parse(require(\"fs\").readFileSync(process.argv[1])).held_out;if(h.scenes.length!==4||new Set(h.scenes.map(s=>s.category)).size!==4)process.exit(1);for(const s of h.scenes)if(s.found_without_category>s.parts||!(s.chosen_without_category.concave_deg>0))process.exit(1)" "$tmp/held.json"'
  "$deixis" segment /nonexistent.pcd 2>"$tmp/segerr"; rc=$?
  check "segment of a missing file exits 1 with a message" '[ $rc -eq 1 ] && grep -q "nonexistent.pcd" "$tmp/segerr"'
else
  echo "skip segment checks: ../shared/data/mosd_tabletop is not here"; skipped=1
fi
# A check that could not run makes the whole test report itself skipped (ctest SKIP_RETURN_CODE),
# never passed; a failure of a check that did run still fails it.
[ $fail -ne 0 ] && exit 1
[ $skipped -ne 0 ] && exit 77
exit 0
