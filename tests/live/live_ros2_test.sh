#!/usr/bin/env bash
# The simulated user test with the base driven the ROS 2 way: actuation's `backend: ros2` sends
# geometry_msgs/Twist on rt/cmd_vel and closes the loop on nav_msgs/Odometry from rt/odom, to a
# separate stand-in base process (ros2_base) that integrates the twist and publishes odometry at
# 50 Hz. Checked: the base ends within 0.1 m of the approach point the dialogue chose, the object
# is shown, no twist beyond the speed and turn limits was ever sent; with `dropout`, the odometry
# stops for a second mid-drive and the twist received must be zero within 0.2 s of that.
# Usage: live_ros2_test.sh DEIXIS SOURCE_DIR ROS2_BASE MODE(drive|dropout) DOMAIN
set -euo pipefail
deixis="$1" src="$2" base="$3" mode="$4" domain="$5"
if [ ! -d "$src/../shared/data/hr2i_hupba" ]; then
  echo "SKIPPED: ../shared/data is not here (the gesture models are built from it)"
  exit 77
fi
work=$(mktemp -d)
bpid=""
cleanup() {
  [ -n "$bpid" ] && kill "$bpid" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
# Both ends as ROS 2 nodes take Cyclone's configuration: loopback, unicast discovery.
cat >"$work/cyclone.xml" <<XML
<CycloneDDS><Domain id="any"><General><Interfaces><NetworkInterface address="127.0.0.1"/></Interfaces>
<AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex>
<MaxAutoParticipantIndex>60</MaxAutoParticipantIndex><Peers><Peer address="127.0.0.1"/></Peers></Discovery></Domain></CycloneDDS>
XML
export CYCLONEDDS_URI="file://$work/cyclone.xml"
cat >"$work/ros2.yaml" <<YAML
extends: $src/profiles/sim.yaml
name: ros2
operators:
  ingest:
    params: {truth: $work/ground_truth.json}
  actuation:
    params: {backend: ros2, ros2_domain: $domain, speech_out: none, max_base_speed_m_s: 0.4, max_turn_rad_s: 1.0}
YAML
dropout=()
[ "$mode" = dropout ] && dropout=(--dropout-after 1.5 --dropout-for 1.0)
"$base" --domain "$domain" --out "$work/base.json" "${dropout[@]}" &
bpid=$!
sleep 0.5
"$deixis" run "$work/ros2.yaml" --report "$work/report.json" >"$work/run.txt" 2>"$work/run.err" || {
  echo "FAILED: deixis run"
  cat "$work/run.err"
  exit 1
}
kill -TERM "$bpid"
wait "$bpid" || true
bpid=""
cat "$work/run.txt" | grep -E "robot|decision" || true
python3 - "$work/run.txt" "$work/base.json" "$mode" <<'PY'
import json, math, re, sys
run = open(sys.argv[1]).read()
b = json.load(open(sys.argv[2]))
mode = sys.argv[3]
print(f"base: at ({b['x']:.3f}, {b['y']:.3f}) yaw {b['yaw']:.2f}; {b['twists']} twists, "
      f"{b['odometry']} odometry; largest speed {b['max_speed']:.3f} m/s, turn {b['max_turn']:.3f} rad/s, "
      f"acceleration {b['max_accel']:.2f} m/s2; {b['said']} Says on rt/speech")
fails = []
goals = re.findall(r"robot: DriveTo to \(([-\d.]+), ([-\d.]+), ([-\d.]+)\)", run)
if not goals:
    sys.exit("FAILED: the dialogue sent no DriveTo")
gx, _, gz = map(float, goals[-1])
# The camera frame of the start (x the sensor's left, z forward) is the base's (y, x).
err = math.hypot(b["x"] - gz, b["y"] - gx)
print(f"approach point ({gz:.3f}, {gx:.3f}) in the base's frame: {err:.3f} m from where the base stopped")
if mode == "drive" and err > 0.1:
    fails.append(f"the base stopped {err:.3f} m from the approach point (0.1 m allowed)")
if "decision: Chosen" not in run:
    fails.append("no object was chosen")
if b["max_speed"] > 0.4 + 1e-6 or b["max_turn"] > 1.0 + 1e-6:
    fails.append("a twist beyond the limits was sent")
# 0.5 m/s2 is the limit; the stand-in measures it between twists as they arrive (their spacing
# jitters), so allow twice that. The drop-out's safety stop is a jump to zero, on purpose.
if mode == "drive" and b["max_accel"] > 1.0:
    fails.append(f"the speed changed at {b['max_accel']:.2f} m/s2 (limit 0.5)")
if b["said"] == 0:
    fails.append("no Say reached rt/speech")
# The humanoid's walk to the object, relative to where it got off (the base's stop).
walks = re.findall(r"robot: WalkTo to \(([-\d.]+), ([-\d.]+), ([-\d.]+)\)", run)
if not walks or b["walks"] == 0:
    fails.append("no walk goal reached rt/move_base_simple/goal")
else:
    wx, _, wz = map(float, walks[-1])
    want = (wz - b["x"], wx - b["y"])  # the camera frame's (z, x) from where the base stopped
    got = b["walk"]
    print(f"walk goal on rt/move_base_simple/goal ({b['walk_frame']}): forward {got[0]:.3f} m, "
          f"left {got[1]:.3f} m; the object from the base's stop: {want[0]:.3f}, {want[1]:.3f}")
    if b["walk_frame"] != "base_footprint" or math.hypot(got[0] - want[0], got[1] - want[1]) > 0.1:
        fails.append("the walk goal is not the object relative to the humanoid")
if mode == "dropout":
    z = b["zero_twist_after_dropout_s"]
    print(f"odometry drop-out: zero twist received {z * 1000:.0f} ms after it began")
    if not b["dropout_started"] or z < 0 or z > 0.2:
        fails.append(f"the base was not stopped within 0.2 s of the drop-out ({z})")
if fails:
    sys.exit("FAILED: " + "; ".join(fails))
print("PASSED")
PY
