#!/usr/bin/env bash
# profiles/robot.yaml with every live part stood in for by a separate process: a tracker playing
# HuPBA sequence 10 through the tracker bridge (replay_tracker, 4x real time) and a ROS 2 base
# (ros2_base). The recording has no depth images: the stand-in tracker sends images of the room's
# empty floor (0.88 m under the sensor, 5 cm under the feet). Checked:
# the sequence's gestures are recognised (point, head shake, nod, wave), the robot answers them,
# the base drives to the point's approach point (within 0.1 m) and the Says reach rt/speech.
# Usage: live_robot_test.sh DEIXIS SOURCE_DIR REPLAY_TRACKER ROS2_BASE DOMAIN
set -euo pipefail
deixis="$1" src="$2" tracker="$3" base="$4" domain="$5"
file="$src/../shared/data/hr2i_hupba/HuPBA_seqs10.csv"
if [ ! -f "$file" ]; then
  echo "SKIPPED: $file is not here (../shared/data)"
  exit 77
fi
work=$(mktemp -d)
bpid="" dpid=""
cleanup() {
  [ -n "$dpid" ] && kill "$dpid" 2>/dev/null || true
  [ -n "$bpid" ] && kill "$bpid" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
cat >"$work/cyclone.xml" <<XML
<CycloneDDS><Domain id="any"><General><Interfaces><NetworkInterface address="127.0.0.1"/></Interfaces>
<AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex>
<MaxAutoParticipantIndex>60</MaxAutoParticipantIndex><Peers><Peer address="127.0.0.1"/></Peers></Discovery></Domain></CycloneDDS>
XML
export CYCLONEDDS_URI="file://$work/cyclone.xml"
system="live_robot_$$"
ros2_domain=$((domain + 1))
cat >"$work/robot.yaml" <<YAML
extends: $src/profiles/robot.yaml
name: live_robot
operators:
  ingest:
    params: {microphone: ""}   # no sound server here (live_microphone tests that path)
  actuation:
    params: {ros2_domain: $ros2_domain}
  # HuPBA's users point before they wave (the recordings are of gestures, not of an exchange): the
  # dialogue would confirm the point first and take the head shake after it for its no. This test
  # is of the live path, so every point is acted on at once (the paper's dialogue).
  dialogue:
    params: {engaged_s: 0}
transport: {domain: $domain, system: $system, shared_memory: false}
YAML
"$base" --domain "$ros2_domain" --out "$work/base.json" &
bpid=$!
"$deixis" run "$work/robot.yaml" --report "$work/report.json" >"$work/run.txt" 2>"$work/run.err" &
dpid=$!
"$tracker" --format hupba "$file" --domain "$domain" --system "$system" --speed 4 --wait-ms 30000 \
  --floor-depth 0.88
# The base's drives go on after the recording: until each is done or failed (or 60 s).
for _ in $(seq 600); do
  sent=$(grep -c "robot: DriveTo to" "$work/run.txt" || true)
  ended=$(grep -cE "robot: DriveTo (done|failed)|refused command" "$work/run.txt" || true)
  [ "$sent" -gt 0 ] && [ "$ended" -ge "$sent" ] && break
  sleep 0.1
done
sleep 0.5
kill -INT "$dpid"
wait "$dpid" || { echo "FAILED: deixis run"; cat "$work/run.err"; exit 1; }
dpid=""
kill -TERM "$bpid"
wait "$bpid" || true
bpid=""
grep -E "gestures|robot|decision" "$work/run.txt" || true
python3 - "$work/run.txt" "$work/base.json" <<'PY'
import json, math, re, sys
run = open(sys.argv[1]).read()
b = json.load(open(sys.argv[2]))
fails = []
for g in ("PointAt", "Negate", "Nod", "Wave"):
    if f": {g}" not in run:
        fails.append(f"no {g} recognised")
if "robot: WaveBack" not in run:
    fails.append("the wave was not answered")
goals = re.findall(r"robot: DriveTo to \(([-\d.]+), ([-\d.]+), ([-\d.]+)\)", run)
if not goals:
    fails.append("the point sent no DriveTo")
else:
    gx, _, gz = map(float, goals[-1])
    err = math.hypot(b["x"] - gz, b["y"] - gx)
    print(f"approach point ({gz:.3f}, {gx:.3f}) in the base's frame; the base stopped at "
          f"({b['x']:.3f}, {b['y']:.3f}): {err:.3f} m from it; largest speed {b['max_speed']:.3f} m/s")
    if err > 0.1:
        fails.append(f"the base stopped {err:.3f} m from the approach point")
if b["said"] == 0:
    fails.append("no Say reached rt/speech")
if b["max_speed"] > 0.4 + 1e-6 or b["max_turn"] > 1.0 + 1e-6:
    fails.append("a twist beyond the limits was sent")
if fails:
    sys.exit("FAILED: " + "; ".join(fails))
print(f"PASSED: {b['said']} Says on rt/speech")
PY
