# Sourced by the two-host tests: two network namespaces, a$1 and b$1, joined by a veth pair,
# $2 on a's end and $3 on b's (/24), loopback up in both. two_netns_make returns non-zero with the
# reason on stderr when they cannot be made (not root, no iproute2); two_netns_del removes them.
two_netns_make() {  # suffix address-a address-b
  ip netns add "a$1" && ip netns add "b$1" && ip link add "va$1" type veth peer name "vb$1" &&
    ip link set "va$1" netns "a$1" && ip link set "vb$1" netns "b$1" &&
    ip -n "a$1" addr add "$2/24" dev "va$1" && ip -n "b$1" addr add "$3/24" dev "vb$1" &&
    ip -n "a$1" link set "va$1" up && ip -n "b$1" link set "vb$1" up &&
    ip -n "a$1" link set lo up && ip -n "b$1" link set lo up
}
two_netns_del() { ip netns del "a$1" 2>/dev/null; ip netns del "b$1" 2>/dev/null; }
