#!/usr/bin/env bash
# Two hosts on one machine (ctest, as root): two network namespaces joined by a veth pair, each
# with its own /tmp and /dev/shm (unshare -m) and its own RouDi, run the kinect-laptop and the
# robot-laptop sides of profiles/two-laptops.yaml on a short simulated user test. The robot side
# must make the commands and decisions of the whole graph in one process; cutting the link mid-run
# must raise the liveliness event within two leases, and restoring it bring the writer back; the
# kinect laptop runs under `deixis deploy` (which starts that host's RouDi), and killing its
# process makes the supervisor restart it and the interaction run again.
# If the namespaces cannot be made, the test says so and is reported as skipped.
set -u
deixis="$1"; src="$2"; work="$3"
profile="$src/tests/transport/two_hosts.yaml"
[ -d "$src/../shared/data/hr2i_extras" ] || { echo "skip: ../shared/data is not here (the gesture models)"; exit 77; }
command -v ip >/dev/null && command -v unshare >/dev/null && command -v iox-roudi >/dev/null \
  || { echo "skip: needs ip (iproute2), unshare and iox-roudi"; exit 77; }
n="d$$"
out="$work/two_hosts_$$"
mkdir -p "$out"
# Each host mounts its own /tmp (RouDi's sockets) and /dev/shm. What this test needs from under
# the machine's /tmp (a checkout or build there: the program, the sources, the work folder) is
# bound back into the private /tmp, so the test passes wherever the checkout is.
old="/run/deixis_two_hosts_$n"
private_tmp="mkdir -p '$old' && mount --bind /tmp '$old' && mount -t tmpfs tmpfs /tmp && mount -t tmpfs tmpfs /dev/shm"
for p in "$deixis" "$src" "$work"; do
  case "$(readlink -f "$p")" in
    /tmp/?*) top=$(readlink -f "$p" | cut -d/ -f3)
             private_tmp="$private_tmp && mkdir -p '/tmp/$top' && mount --bind '$old/$top' '/tmp/$top'" ;;
  esac
done
. "$src/tests/transport/two_netns.sh"
cleanup() { two_netns_del "$n"; wait 2>/dev/null; rm -rf "$out"; rmdir "$old" 2>/dev/null; }
trap cleanup EXIT
if ! two_netns_make "$n" 10.77.0.1 10.77.0.2 2>"$out/ns.err"; then
  echo "skip: cannot make network namespaces here: $(cat "$out/ns.err")"
  exit 77
fi
fail=0
check() { if eval "$2"; then echo "ok   $1"; else echo "FAIL $1"; fail=1; fi; }

"$deixis" deploy "$profile" --host robot-laptop --print | sed -n '/^# RouDi configuration/,/^# end/p' | grep -v "^#" >"$out/roudi.toml"
# One host: private /tmp and /dev/shm, its RouDi, then one deixis process.
host() {  # ns process duration
  ip netns exec "$1" unshare -m sh -c "$private_tmp || exit 1
    iox-roudi -c '$out/roudi.toml' -l error >/dev/null 2>&1 & rpid=\$!
    sleep 1
    '$deixis' run '$profile' --process $2 --duration $3 --report '$out/$2.json'; r=\$?
    kill \$rpid; wait \$rpid; exit \$r"
}
"$deixis" run "$src/tests/replay/sim_short.yaml" --fast >"$out/one.txt" 2>&1
grep -E "robot: [A-Za-z]+|decision:" "$out/one.txt" | grep -v " done$" | sed -E 's/^ +[0-9.]+ s  //' >"$out/one.events"

host "b$n" robot 75 >"$out/robot.txt" 2>&1 &
rp=$!
sleep 2
# The kinect laptop under its supervisor (deploy starts that host's RouDi: none runs in its /tmp).
ip netns exec "a$n" unshare -m sh -c "$private_tmp || exit 1
  exec '$deixis' deploy '$profile' --host kinect-laptop" >"$out/deploy.txt" 2>"$out/kinect.txt" &
dp=$!
sleep 25                                  # the task is done by 16 s; then cut the link for 4 s
ip -n "a$n" link set "va$n" down
cut_at=$(date +%s.%N)
lost_after=""
for i in $(seq 40); do
  if grep -q "is lost (DDS liveliness" "$out/robot.txt"; then lost_after=$(awk -v a="$(date +%s.%N)" -v b="$cut_at" 'BEGIN { printf "%.1f", a - b }'); break; fi
  sleep 0.1
done
sleep 1
ip -n "a$n" link set "va$n" up
echo "liveliness loss reported ${lost_after:-never} s after the cut (lease 2 s)"
sleep 8
# Kill the kinect process: its supervisor restarts it, and the simulated user starts again.
before_kill=$(grep -cE "robot: [A-Za-z]+|decision:" "$out/robot.txt")
pkill -9 -f -- "two_hosts.yaml --process kinect"
sleep 25
kill -TERM $dp; wait $dp
wait $rp
grep -E "robot: [A-Za-z]+|decision:" "$out/robot.txt" | grep -v " done$" | sed -E 's/^ +[0-9.]+ s  //' >"$out/two.events"
one=$(wc -l <"$out/one.events")
check "across two hosts the robot side makes the commands and decisions of one process" \
  'diff "$out/one.events" <(head -n "$one" "$out/two.events")'
check "between the hosts the topics went over UDP, each host with its own RouDi" \
  'grep -q "deploy: RouDi started" "$out/deploy.txt" && grep -q "\"transport\": \"dds udp\"" "$out/robot.json" && ! grep -q "RouDi is not running" "$out/kinect.txt"'
check "cutting the link raises the liveliness event within two leases" '[ -n "$lost_after" ] && awk -v x="$lost_after" "BEGIN { exit !(x < 4) }"'
check "and restoring it brings the writer back" 'grep -q "is back" "$out/robot.txt"'
check "killing the kinect process makes its supervisor restart it" \
  'grep -Eq "kinect \(pid [0-9]+\) ended \(signal 9\); restarting it in 1 s" "$out/deploy.txt" && grep -q "restarted kinect" "$out/deploy.txt"'
check "and the flow resumes: the robot side goes through the interaction again" \
  '[ "$(wc -l <"$out/two.events")" -ge $((one + 3)) ] && [ "$before_kill" -le "$one" ] && sed -n "$((one + 1)),\$p" "$out/two.events" | grep -qF "$(head -1 "$out/one.events")"'
[ $fail -eq 0 ] || { echo "--- robot"; tail -30 "$out/robot.txt"; echo "--- deploy"; cat "$out/deploy.txt"; echo "--- kinect"; tail -8 "$out/kinect.txt"; }
exit $fail
