#!/usr/bin/env bash
# The microphone path with a real sound server: the test starts its own PulseAudio with a null
# sink, whose monitor is the "microphone" of profiles/tracker.yaml's sensor side
# (`microphone: room.monitor`); espeak-ng's "yes" and "no", in several voices and paces, are
# played into the sink one after another. Checked: every utterance is cut out and answered
# (>= 95 % recognised right), the end of the voice to the Answer p99 <= 300 ms (the run's
# end-to-end deadline), a device that goes away mid-run is a health event and, back, is heard
# again; a device that is not there stops the run at start with a clear error; and what is said
# while the robot speaks is not taken for an answer (the robot's own voice, on a real robot).
# Usage: live_microphone_test.sh DEIXIS SOURCE_DIR DOMAIN
set -euo pipefail
deixis="$1" src="$2" domain="$3"
for tool in pulseaudio pactl paplay espeak-ng; do
  command -v "$tool" >/dev/null || { echo "SKIPPED: $tool is not installed"; exit 77; }
done
work=$(mktemp -d)
papid="" dpid=""
cleanup() {
  [ -n "$dpid" ] && kill "$dpid" 2>/dev/null || true
  [ -n "$papid" ] && kill "$papid" 2>/dev/null || true
  [ -n "${KEEP:-}" ] && echo "kept $work" || rm -rf "$work"
}
trap cleanup EXIT
export HOME="$work" XDG_RUNTIME_DIR="$work/run" PULSE_RUNTIME_PATH="$work/run"
mkdir -p "$work/run"
export PULSE_SERVER="unix:$work/pulse.sock"
pulseaudio --daemonize=no --exit-idle-time=-1 --disallow-exit -n --disable-shm=yes \
  --load="module-native-protocol-unix socket=$work/pulse.sock auth-anonymous=1" \
  --load="module-null-sink sink_name=room" >"$work/pulse.log" 2>&1 &
papid=$!
for _ in $(seq 50); do pactl info >/dev/null 2>&1 && break; sleep 0.1; done
pactl info >/dev/null 2>&1 || { echo "SKIPPED: the sound server did not start"; cat "$work/pulse.log"; exit 77; }

# Ten voices: espeak-ng's at several paces and pitches, "yes" and "no" in turn.
n=0
for v in "140 40" "175 50" "120 60" "160 30" "190 55" "150 45" "130 35" "170 65" "145 50" "180 40"; do
  set -- $v
  for word in yes no; do
    n=$((n + 1))
    espeak-ng -s "$1" -p "$2" -w "$work/u$n.wav" "$word"
    echo "$word" >>"$work/said.txt"
  done
done

cat >"$work/mic.yaml" <<YAML
extends: $src/profiles/tracker.yaml
name: mic
operators:
  ingest:
    params: {microphone: room.monitor}
  actuation:
    params: {speech_out: none}   # the robot's own voice must not reach its microphone
deadlines:
  end_to_end:
    - {name: voice_end_to_answer, from: audio, to: dialogue.answers, budget_ms: 300}
transport: {domain: $domain, system: live_mic_$$, shared_memory: false}
YAML
# A device that is not there: a clear error at start.
sed 's/room.monitor/no_such_microphone/' "$work/mic.yaml" >"$work/nomic.yaml"
if "$deixis" run "$work/nomic.yaml" --duration 2 >"$work/nomic.txt" 2>&1; then
  echo "FAILED: a missing microphone did not stop the run"; exit 1
fi
grep -q "no_such_microphone" "$work/nomic.txt" || { echo "FAILED: the error does not name the device"; cat "$work/nomic.txt"; exit 1; }
echo "a missing device: $(grep -m1 no_such_microphone "$work/nomic.txt")"

"$deixis" run "$work/mic.yaml" --report "$work/report.json" >"$work/run.txt" 2>"$work/run.err" &
dpid=$!
# Listening once its record stream is on the server (the graph opens first: the gesture models).
for _ in $(seq 300); do
  [ -n "$(pactl list short source-outputs 2>/dev/null)" ] && break
  sleep 0.1
done
sleep 0.5
# Each answer after the robot's acknowledgement of the one before ("Yes, understood.": about
# 1.5 s, when the microphone does not listen to the robot's own voice).
play() { paplay -d room "$work/u$1.wav"; sleep 2.0; }
for i in $(seq 1 10); do play "$i"; done
# The device goes away for a while, then comes back.
pactl unload-module module-null-sink
sleep 1.5
pactl load-module module-null-sink sink_name=room >/dev/null
sleep 1.5
for i in $(seq 11 "$n"); do play "$i"; done
# A "no" said while the robot still acknowledges the "yes" before it: not an answer.
paplay -d room "$work/u1.wav"
sleep 0.4
paplay -d room "$work/u2.wav"
sleep 2.5
kill -INT "$dpid"
wait "$dpid" || { echo "FAILED: deixis run"; cat "$work/run.err"; exit 1; }
dpid=""
grep -E 'Say "(Yes|No), understood' "$work/run.txt" | sed -E 's/.*Say "(Yes|No).*/\1/' | tr A-Z a-z >"$work/heard.txt" || true
grep -E "microphone" "$work/run.err" | sort -u || true
python3 - "$work/said.txt" "$work/heard.txt" "$work/report.json" "$work/run.err" <<'PY'
import json, sys
said = open(sys.argv[1]).read().split() + ["yes"]  # the "no" over the robot's voice is not
heard = open(sys.argv[2]).read().split()
r = json.load(open(sys.argv[3]))
err = open(sys.argv[4]).read()
e = r["end_to_end"]["voice_end_to_answer"]
# Answers in order: an utterance not understood (Unknown) is not acknowledged, so align the two:
# the longest common subsequence. (difflib's matching blocks are not one: on these alternating
# answers, one lost "no" let its longest-block-first search match the last 11 heard against the
# first 11 said and count 11 of 20 right, 2026-12-22.)
def common(a, b):
    row = [0] * (len(b) + 1)
    for x in a:
        prev = 0
        for j, y in enumerate(b):
            cur = row[j + 1]
            row[j + 1] = prev + 1 if x == y else max(row[j + 1], row[j])
            prev = cur
    return row[-1]
assert common("ynynynynynynyny", "ynynynynyynyny") == 14  # one lost: all the rest right
assert common("yyyy", "nnnn") == 0
right = common(said, heard)
print(f"{len(said)} answers played (and one over the robot's voice), {len(heard)} answered, {right} right "
      f"({100 * right / len(said):.0f} %); end of voice -> Answer: p50 {e['p50_ms']:.0f} ms, "
      f"p99 {e['p99_ms']:.0f} ms, max {e['max_ms']:.0f} ms over {e['count']}")
fails = []
if len(heard) > len(said) or right < 0.95 * len(said):
    fails.append(f"heard {heard}, said {said}")
if heard[-1:] != ["yes"]:
    fails.append("the answer said over the robot's voice was taken")
if e["count"] == 0 or e["p99_ms"] > 300:
    fails.append(f"end of voice to Answer p99 {e['p99_ms']:.0f} ms (300 allowed)")
if "the device went away" not in err or "is back" not in err:
    fails.append("the lost and returned device was not reported")
if fails:
    sys.exit("FAILED: " + "; ".join(fails))
print("PASSED")
PY
