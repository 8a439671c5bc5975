#!/usr/bin/env bash
# Two processes on one host (ctest): the kinect side and the robot side of a short simulated user
# test, over loopback UDP, then over shared memory with a RouDi of their own; the robot side must
# make the same decisions and robot commands as the whole graph in one process, the report must
# say which path each crossing topic took, and the robot side's capture must replay exactly.
set -u
deixis="$1"; src="$2"
tmp=$(mktemp -d)
roudi=""
cleanup() { [ -n "$roudi" ] && kill "$roudi" 2>/dev/null; wait 2>/dev/null; rm -rf "$tmp"; }
trap cleanup EXIT
fail=0
check() { if eval "$2"; then echo "ok   $1"; else echo "FAIL $1"; fail=1; fi; }
if [ ! -d "$src/../shared/data/hr2i_extras" ]; then echo "skip: ../shared/data is not here (the gesture models)"; exit 77; fi
profile="$src/tests/transport/two_short.yaml"

# What one process does.
"$deixis" run "$src/tests/replay/sim_short.yaml" --fast >"$tmp/one.txt" 2>&1
grep -E "robot: [A-Za-z]+|decision:" "$tmp/one.txt" | grep -v " done$" | sed -E 's/^ +[0-9.]+ s  //' >"$tmp/one.events"

run_pair() {  # $1: tag
  # The robot side is captured as it runs: its inputs from the kinect process are in the capture.
  "$deixis" record "$profile" --process robot --duration 40 --out "$tmp/$1_robot.mcap" --report "$tmp/$1_robot.json" \
    >"$tmp/$1_robot.txt" 2>&1 &
  local rp=$!
  sleep 1
  "$deixis" run "$profile" --process kinect --duration 30 --report "$tmp/$1_kinect.json" >"$tmp/$1_kinect.txt" 2>&1
  wait $rp
  grep -E "robot: [A-Za-z]+|decision:" "$tmp/$1_robot.txt" | grep -v " done$" | sed -E 's/^ +[0-9.]+ s  //' >"$tmp/$1.events"
}

run_pair udp
check "over UDP the robot side makes the decisions and commands of one process" 'diff "$tmp/one.events" "$tmp/udp.events"'
check "the report says the crossing topics went over UDP" 'grep -q "\"transport\": \"dds udp\"" "$tmp/udp_kinect.json"'
check "and that in-process topics stayed in process" 'grep -q "\"transport\": \"in process\"" "$tmp/udp_kinect.json"'
check "without RouDi one warning says so" 'grep -q "RouDi is not running" "$tmp/udp_kinect.txt"'
# One host of a deployment replays exactly in one process, with no DDS: each operator of the robot
# side driven by what it saw, its inputs from the kinect process read from the capture.
"$deixis" replay "$tmp/udp_robot.mcap" "$profile" >"$tmp/udp_replay.txt" 2>&1; rc=$?
head -1 "$tmp/udp_replay.txt"; tail -1 "$tmp/udp_replay.txt"
check "the robot side's capture replays exactly in one process" \
  '[ $rc -eq 0 ] && grep -q "^exact replay of .*threaded, process robot" "$tmp/udp_replay.txt" && grep -q "robot.commands  *[1-9]" "$tmp/udp_replay.txt" && grep -q "^identical" "$tmp/udp_replay.txt"'

# Two systems side by side (same domain, same host, other topic prefix): the robot of one hears
# nothing of the other's kinect.
"$deixis" run "$profile" --process robot --duration 25 --report "$tmp/iso_robot.json" >"$tmp/iso_robot.txt" 2>&1 &
rp=$!
sleep 1
"$deixis" run "$src/tests/transport/two_short_other.yaml" --process kinect --duration 20 >"$tmp/iso_kinect.txt" 2>&1
wait $rp
check "two systems side by side do not hear each other" \
  'grep -q " gestures=0 " "$tmp/iso_robot.txt" && grep -q " robot.commands=0 " "$tmp/iso_robot.txt" && grep -Eq " body=[1-9]" "$tmp/iso_kinect.txt"'

# A lost peer: the kinect process killed mid-run; the robot side reports the liveliness loss (and
# the silent inputs' period deadlines) and goes on.
"$deixis" run "$profile" --process robot --duration 20 --report "$tmp/lost_robot.json" >"$tmp/lost_robot.txt" 2>&1 &
rp=$!
sleep 1
"$deixis" run "$profile" --process kinect --duration 30 >"$tmp/lost_kinect.txt" 2>&1 &
kp=$!
sleep 7
kill -9 $kp
wait $rp
check "a killed peer is reported as lost (DDS liveliness) within its lease" \
  'grep -q "is lost (DDS liveliness" "$tmp/lost_robot.txt" && grep -Eq "liveliness [1-9]" "$tmp/lost_robot.txt"'

# A restarted sensor process: the kinect side killed while the robot asks its question, and
# started again (its scenario begins anew: a wave, a point). The new stream's gestures must not
# answer the old question: the robot side sees the sequence numbers begin again, gives the
# question up (saying so), and then serves the new stream.
"$deixis" run "$profile" --process robot --duration 32 >"$tmp/restart_robot.txt" 2>&1 &
rp=$!
sleep 1
"$deixis" run "$profile" --process kinect --duration 30 >/dev/null 2>&1 &
kp=$!
for _ in $(seq 200); do grep -q 'robot: Say "Is it' "$tmp/restart_robot.txt" && break; sleep 0.1; done
asked=$(grep -c 'robot: Say "Is it' "$tmp/restart_robot.txt")
kill -9 $kp; wait $kp 2>/dev/null
"$deixis" run "$profile" --process kinect --duration 22 >/dev/null 2>&1
wait $rp
grep -E "began again|lost sight|decision:" "$tmp/restart_robot.txt"
check "a restarted sensor process ends the question under way instead of answering it" \
  '[ "$asked" -ge 1 ] && grep -q "gestures began again (message 0 after [0-9]*): the sensor side restarted; the question under way is given up" "$tmp/restart_robot.txt" && grep -q "decision: GaveUp" "$tmp/restart_robot.txt" && grep -q "lost sight of you" "$tmp/restart_robot.txt"'
check "and then serves the new stream" 'grep -q "decision: Chosen" "$tmp/restart_robot.txt"'

# deixis deploy: starts the host's processes, restarts one that dies, stops all on SIGTERM.
"$deixis" deploy "$profile" --host local >"$tmp/deploy.txt" 2>&1 &
dp=$!
sleep 4
robot_pid=$(pgrep -f -- "two_short.yaml --process robot" | head -1)
[ -n "$robot_pid" ] && kill -9 "$robot_pid"
sleep 4
kill -TERM $dp
wait $dp
check "deploy starts every process of the host" 'grep -q "started kinect" "$tmp/deploy.txt" && grep -q "started robot" "$tmp/deploy.txt"'
check "and restarts one that dies, saying so" 'grep -q "robot (pid [0-9]*) ended (signal 9); restarting it in 1 s" "$tmp/deploy.txt" && grep -q "restarted robot" "$tmp/deploy.txt"'
check "and stops everything on SIGTERM" 'grep -q "deploy: stopped" "$tmp/deploy.txt" && ! pgrep -f -- "two_short.yaml --process" >/dev/null'

if command -v iox-roudi >/dev/null; then
  "$deixis" deploy "$profile" --host local --print >"$tmp/print.txt" 2>&1
  sed -n '/^# RouDi configuration/,/^# end/p' "$tmp/print.txt" | grep -v "^#" >"$tmp/roudi.toml"
  iox-roudi -c "$tmp/roudi.toml" -l error >"$tmp/roudi.log" 2>&1 &
  roudi=$!
  # Ready when it holds its lock (both sides must find it, or one would take the network path).
  for _ in $(seq 50); do
    [ -e /tmp/iox-unique-roudi.lock ] && ! flock -n /tmp/iox-unique-roudi.lock true 2>/dev/null && break
    sleep 0.1
  done
  sleep 0.5
  # Within one host the shared memory is guarded by file permissions alone: the segments must be
  # this user's and group's, with nothing for others.
  group=$(id -gn)
  others() { echo $(( 0$(stat -c %a "$1" 2>/dev/null || echo 7) & 7 )); }
  check "the RouDi configuration deploy writes gives the payload segment to this user's group" \
    'grep -q "^reader = \"$group\"" "$tmp/roudi.toml" && grep -q "^writer = \"$group\"" "$tmp/roudi.toml"'
  check "and the segments are this user's and group's alone (0660, nothing for others)" \
    '[ "$(stat -c %G "/dev/shm/$group")" = "$group" ] && [ "$(others "/dev/shm/$group")" -eq 0 ] && [ "$(others /dev/shm/iceoryx_mgmt)" -eq 0 ]' \
    || ls -l /dev/shm
  # And a process of another user (nobody, outside the group) can neither map them nor reach RouDi.
  if [ "$(id -u)" -eq 0 ] && command -v setpriv >/dev/null; then
    as_nobody() { setpriv --reuid=65534 --regid=65534 --clear-groups "$@" 2>/dev/null; }
    # (the segments and the socket exist, and nobody can read /etc/passwd: the check runs as nobody
    # and fails for the segments themselves)
    check "a process of another user cannot read the segments or reach RouDi's socket" \
      '[ -e "/dev/shm/$group" ] && [ -S /tmp/roudi ] && as_nobody test -r /etc/passwd && ! as_nobody head -c 1 "/dev/shm/$group" >/dev/null && ! as_nobody head -c 1 /dev/shm/iceoryx_mgmt >/dev/null && ! as_nobody test -w /tmp/roudi'
  else
    echo "skip: another user's access (needs root and setpriv to run a check as nobody)"
  fi
  run_pair shm
  check "over shared memory too" 'diff "$tmp/one.events" "$tmp/shm.events"' || { diff "$tmp/one.events" "$tmp/shm.events"; tail -4 "$tmp/shm_robot.txt"; grep -i -E "warn|error|health" "$tmp/shm_robot.txt" "$tmp/shm_kinect.txt" | head; }
  check "the report says the crossing topics went by shared memory" 'grep -q "\"transport\": \"dds shared memory\"" "$tmp/shm_kinect.json"'
else
  echo "skip: iox-roudi is not installed (Debian's iceoryx): the shared-memory half did not run"
  [ $fail -eq 0 ] && exit 77
fi
[ $fail -eq 0 ] || { echo "--- one process"; cat "$tmp/one.events"; echo "--- robot side (udp)"; cat "$tmp/udp.events"; tail -5 "$tmp/udp_robot.txt"; }
exit $fail
