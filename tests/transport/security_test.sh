#!/usr/bin/env bash
# DDS Security (ctest -R security, as root): a robot no stranger can drive. The short simulated
# user test on two hosts: two network namespaces joined by a veth pair (kinect-laptop 10.78.0.1,
# robot-laptop 10.78.0.2, as in the two-host test), with the keys `deixis keys` makes; the robot
# laptop runs the dialogue in one process and the actuation in another (`base`), so that
# robot.commands crosses DDS on that host too. A stranger's plain DDS participant on the kinect
# laptop's network, which knows the system's name and topic, commands DriveTo (1.23, 0, 1.77) every
# 100 ms:
#  - without security the robot side executes it (so the stranger is real: the check below would
#    otherwise compare nothing);
#  - with security it never does, and the interaction runs as in one process;
#  - a permissions file changed after signing is refused at start, with a clear error.
set -u
deixis="$1"; src="$2"; intruder="$3"
tmp=$(mktemp -d)
cleanup() { jobs -p | xargs -r kill 2>/dev/null; wait 2>/dev/null; rm -rf "$tmp"; }
trap cleanup EXIT
fail=0
check() { if eval "$2"; then echo "ok   $1"; else echo "FAIL $1"; fail=1; fi; }
[ -d "$src/../shared/data/hr2i_extras" ] || { echo "skip: ../shared/data is not here (the gesture models)"; exit 77; }
command -v openssl >/dev/null || { echo "skip: needs the openssl command (Debian: openssl)"; exit 77; }
ls /usr/lib/*/libddsc0debian/libdds_security_auth.so >/dev/null 2>&1 \
  || { echo "skip: Cyclone DDS's security plugins are not installed (Debian: libddsc0debian)"; exit 77; }
command -v ip >/dev/null || { echo "skip: needs ip (iproute2)"; exit 77; }
n="s$$"
A=10.78.0.1; B=10.78.0.2
. "$src/tests/transport/two_netns.sh"
if ! two_netns_make "$n" $A $B 2>"$tmp/ns.err"; then
  two_netns_del "$n"
  echo "skip: cannot make network namespaces here: $(cat "$tmp/ns.err")"
  exit 77
fi
cleanup() { jobs -p | xargs -r kill 2>/dev/null; wait 2>/dev/null; two_netns_del "$n"; rm -rf "$tmp"; }
on_a() { ip netns exec "a$n" "$@"; }  # the kinect laptop (and the stranger on its network)
on_b() { ip netns exec "b$n" "$@"; }  # the robot laptop

profile() {  # name security-folder: the two-process short test on the two hosts
  cat >"$tmp/$1.yaml" <<EOF
extends: $src/tests/transport/two_short.yaml
name: $1
hosts:
  kinect-laptop: {address: $A}
  robot-laptop: {address: $B}
processes:
  kinect: {host: kinect-laptop}
  robot: {host: robot-laptop}
  base: {host: robot-laptop}
operators:
  actuation: {process: base}
transport:
  domain: 37
  system: secure_short
EOF
  [ -n "$2" ] && echo "  security: $2" >>"$tmp/$1.yaml"
}
events() { grep -E "robot: [A-Za-z]+|decision:" "$1" | grep -v " done$" | sed -E 's/^ +[0-9.]+ s  //'; }

profile open ""
profile secure "$tmp/keys"
"$deixis" keys "$tmp/secure.yaml" --out "$tmp/keys" >"$tmp/keys.txt" 2>&1
check "deixis keys makes the CA, an identity per process and the signed documents" \
  '[ -s "$tmp/keys/robot/identity.pem" ] && [ -s "$tmp/keys/base/identity_key.pem" ] && [ -s "$tmp/keys/kinect/identity.pem" ] &&
   openssl verify -CAfile "$tmp/keys/ca.pem" "$tmp/keys/robot/identity.pem" >/dev/null 2>&1 &&
   openssl smime -verify -in "$tmp/keys/permissions.p7s" -CAfile "$tmp/keys/ca.pem" -out /dev/null 2>/dev/null &&
   openssl smime -verify -in "$tmp/keys/governance.p7s" -CAfile "$tmp/keys/ca.pem" -out /dev/null 2>/dev/null'
grant() {  # process kind: the DDS topics the process's grant lets it publish or subscribe
  awk "/<grant name=\"$1\">/,/<\/grant>/" "$tmp/keys/permissions.xml" | awk "/<$2>/,/<\/$2>/" | grep -o "<topic>[^<]*</topic>"
}
check "only the process that owns the dialogue may write robot.commands" \
  'grant robot publish | grep -q ">secure_short_robot_commands<" && ! grant base publish | grep -q robot_commands &&
   ! grant kinect publish | grep -q robot_commands && grant base subscribe | grep -q ">secure_short_robot_commands<"'

"$deixis" run "$src/tests/replay/sim_short.yaml" --fast >"$tmp/one.txt" 2>&1
events "$tmp/one.txt" >"$tmp/one.events"

# Without security: the stranger drives the robot.
on_b "$deixis" run "$tmp/open.yaml" --process base --duration 12 >"$tmp/open_base.txt" 2>&1 &
bp=$!
sleep 1
on_a "$intruder" 37 secure_short $A 9 $B >"$tmp/open_intruder.txt" 2>&1
wait $bp
check "without security a stranger's DriveTo reaches the robot" 'grep -q "robot: DriveTo to (1.23, 0.00, 1.77)" "$tmp/open_base.txt"'

# With security: the stranger is not heard, the system's own processes are.
on_b "$deixis" run "$tmp/secure.yaml" --process base --duration 42 >"$tmp/base.txt" 2>&1 &
bp=$!
on_b "$deixis" run "$tmp/secure.yaml" --process robot --duration 40 >"$tmp/robot.txt" 2>&1 &
rp=$!
sleep 1
on_a "$intruder" 37 secure_short $A 30 $B >"$tmp/intruder.txt" 2>&1 &
ip=$!
on_a "$deixis" run "$tmp/secure.yaml" --process kinect --duration 30 >"$tmp/kinect.txt" 2>&1
wait $rp; wait $ip; wait $bp
# The robot's commands as the base executed them, and the dialogue's decisions.
{ grep -E "robot: [A-Za-z]+" "$tmp/base.txt"; grep -E "decision:" "$tmp/robot.txt"; } | grep -v " done$" \
  | sed -E 's/^ +[0-9.]+ s  //' >"$tmp/secure.events"
grep -E "robot: [A-Za-z]+" "$tmp/one.events" >"$tmp/one.commands"; grep -E "decision:" "$tmp/one.events" >>"$tmp/one.commands"
check "with security the stranger's commands never reach the robot" \
  'grep -Eq "^sent [1-9][0-9]+ DriveTo" "$tmp/intruder.txt" && ! grep -q "(1.23, 0.00, 1.77)" "$tmp/base.txt"'
check "and the robot executes the commands of one process" 'diff "$tmp/one.commands" "$tmp/secure.events"'
check "every process says its topics are authenticated and encrypted" \
  '[ "$(grep -l "DDS Security: the DDS topics go over the network path" "$tmp/robot.txt" "$tmp/base.txt" "$tmp/kinect.txt" | wc -l)" -eq 3 ]'

# A permissions file changed after the CA signed it (a host granted itself robot.commands).
cp -r "$tmp/keys" "$tmp/bad"
sed -i 's|<default>DENY</default>|<default>ALLOW</default>|' "$tmp/bad/permissions.p7s"
profile tampered "$tmp/bad"
on_a timeout 30 "$deixis" run "$tmp/tampered.yaml" --process kinect --duration 10 >"$tmp/tampered.txt" 2>&1; rc=$?
check "a tampered permissions file is refused at start with a clear error" \
  '[ $rc -eq 1 ] && grep -q "DDS Security refused this participant" "$tmp/tampered.txt"'
cat "$tmp/tampered.txt" | head -3
[ $fail -eq 0 ] || { echo "--- base (secure)"; grep -E "robot:|deixis" "$tmp/base.txt" | head -20; echo "--- robot (secure)"; tail -12 "$tmp/robot.txt";
                     echo "--- one"; cat "$tmp/one.commands"; echo "--- open base"; tail -8 "$tmp/open_base.txt"; echo "--- intruder"; cat "$tmp/intruder.txt"; }
exit $fail
