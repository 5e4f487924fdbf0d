# Network-namespace hosts for multi-host tests (sourced; bash). Reusable by any test that needs
# several "machines" on one box:
#
#   source tests/integration/netns_hosts.sh
#   netns_hosts_require                     # exit 77 (ctest SKIP) with a reason if namespaces cannot be made
#   netns_hosts_create air1=10.11.0.1 air2=10.11.0.2 ground=10.11.0.3
#   netns_hosts_exec air1 tandem launch ... # a command inside a host (also in the background: &)
#   netns_hosts_loss air1 10                # drop 10 % of the frames each way on air1's link
#   netns_hosts_mcast_count                 # multicast IPv4/IPv6 frames the switch has seen
#   netns_hosts_destroy                     # also runs by itself on exit, failure and signals
#
# Topology: one namespace per host, each with lo up and one interface "eth0" holding its /24
# address, joined by veth pairs to a bridge "br0" in a switch namespace of its own. Nothing is
# created in the caller's namespace; the addresses exist only inside the namespaces. IPv6 is off
# (a fresh interface would send router solicitations and DAD probes by itself). Each host has a
# multicast route via eth0, as a real machine's default route gives it: a participant that
# tried to multicast could, and the switch would count it.
#
# Names: namespaces are "${NETNS_PREFIX}-<host>" and "${NETNS_PREFIX}-switch", with
# NETNS_PREFIX=hosts<PID> by default (unique per test process). Namespaces of this harness left
# by a killed run (prefix "hosts<PID>-" of a PID no longer alive) are removed at the next create.
#
# Loss: the kernel of this machine has no netem qdisc (CONFIG_NET_SCH_NETEM unset), so loss is
# an nftables rule in the switch's bridge: "numgen random mod 100 < P drop" on frames entering
# and on frames leaving the host's port, i.e. P % per direction on that link, invisible to the
# senders (as on a real lossy link, unlike a drop in the host's own output path).

NETNS_PREFIX="${NETNS_PREFIX:-hosts$$}"
NETNS_SWITCH="${NETNS_PREFIX}-switch"
NETNS_HOSTS=()
declare -A NETNS_ADDR=()
NETNS_CREATED=false

# netns_hosts_require: exits 77 with a message when this process cannot make namespaces.
netns_hosts_require() {
  local why=""
  if [ "$(id -u)" -ne 0 ]; then
    why="not root"
  elif ! command -v ip >/dev/null; then
    why="no ip command (iproute2)"
  elif ! command -v nft >/dev/null; then
    why="no nft command (nftables)"
  elif ! ip netns add "${NETNS_PREFIX}-probe" 2>/dev/null; then
    why="ip netns add failed"
  else
    ip netns del "${NETNS_PREFIX}-probe"
  fi
  if [ -n "$why" ]; then
    echo "SKIP: network-namespace hosts cannot be made here ($why)"
    exit 77
  fi
}

_netns_stale_cleanup() {
  local ns pid
  for ns in $(ip netns list | awk '{print $1}'); do
    [[ "$ns" =~ ^hosts([0-9]+)- ]] || continue
    pid="${BASH_REMATCH[1]}"
    if ! kill -0 "$pid" 2>/dev/null; then
      _netns_kill_all "$ns"
      ip netns del "$ns" 2>/dev/null || true
    fi
  done
}

# The processes of a namespace are ours (started in it by this harness): end them by id.
_netns_kill_all() {
  local pids
  pids=$(ip netns pids "$1" 2>/dev/null || true)
  [ -n "$pids" ] && kill -9 $pids 2>/dev/null || true
}

# netns_hosts_create NAME=ADDRESS ...: the hosts, their links and the switch.
netns_hosts_create() {
  _netns_stale_cleanup
  NETNS_CREATED=true
  ip netns add "$NETNS_SWITCH"
  ip -n "$NETNS_SWITCH" link set lo up
  ip -n "$NETNS_SWITCH" link add name br0 type bridge
  ip -n "$NETNS_SWITCH" link set br0 up
  local spec name addr ns
  for spec in "$@"; do
    name="${spec%%=*}" addr="${spec#*=}"
    ns="${NETNS_PREFIX}-${name}"
    NETNS_HOSTS+=("$name")
    NETNS_ADDR[$name]="$addr"
    ip netns add "$ns"
    ip netns exec "$ns" sysctl -qw net.ipv6.conf.all.disable_ipv6=1
    ip netns exec "$ns" sysctl -qw net.ipv6.conf.default.disable_ipv6=1
    ip -n "$ns" link set lo up
    # The switch end is named after the host (interface names are per namespace).
    ip -n "$NETNS_SWITCH" link add name "p-${name:0:12}" type veth peer name eth0 netns "$ns"
    ip -n "$NETNS_SWITCH" link set "p-${name:0:12}" master br0
    ip -n "$NETNS_SWITCH" link set "p-${name:0:12}" up
    ip -n "$ns" addr add "$addr/24" dev eth0
    ip -n "$ns" link set eth0 up
    ip -n "$ns" route add 224.0.0.0/4 dev eth0
  done
  ip netns exec "$NETNS_SWITCH" sysctl -qw net.ipv6.conf.all.disable_ipv6=1
  # Counts every multicast frame that enters the bridge from any host; the loss chain is
  # filled by netns_hosts_loss.
  ip netns exec "$NETNS_SWITCH" nft -f - <<'EOF'
table bridge netns_hosts {
  counter mcast {}
  chain count {
    type filter hook prerouting priority -200; policy accept;
    ip daddr 224.0.0.0/4 counter name "mcast"
    ip6 daddr ff00::/8 counter name "mcast"
  }
  chain lossy {
    type filter hook forward priority 0; policy accept;
  }
}
EOF
  # Every link must be up before a test starts (no STP on br0: ports forward at once).
  local h state tries
  for h in "${NETNS_HOSTS[@]}"; do
    for tries in $(seq 50); do
      state=$(ip netns exec "${NETNS_PREFIX}-$h" cat /sys/class/net/eth0/operstate)
      [ "$state" = up ] && break
      sleep 0.1
    done
    [ "$state" = up ] || { echo "netns_hosts: eth0 of $h is $state" >&2; return 1; }
  done
}

# netns_hosts_exec HOST COMMAND...: runs COMMAND inside HOST's namespace.
netns_hosts_exec() {
  local host="$1"
  shift
  [ -n "${NETNS_ADDR[$host]:-}" ] || { echo "netns_hosts: no host '$host'" >&2; return 2; }
  ip netns exec "${NETNS_PREFIX}-${host}" "$@"
}

# netns_hosts_loss HOST PERCENT: PERCENT % of the frames on HOST's link are dropped, each way
# (0 clears it).
netns_hosts_loss() {
  local host="$1" pct="$2" port="p-${1:0:12}"
  ip netns exec "$NETNS_SWITCH" nft flush chain bridge netns_hosts lossy
  [ "$pct" -gt 0 ] || return 0
  ip netns exec "$NETNS_SWITCH" nft add rule bridge netns_hosts lossy iifname "$port" numgen random mod 100 "<" "$pct" counter drop
  ip netns exec "$NETNS_SWITCH" nft add rule bridge netns_hosts lossy oifname "$port" numgen random mod 100 "<" "$pct" counter drop
}

# netns_hosts_dropped: frames the loss rules have dropped so far.
netns_hosts_dropped() {
  ip netns exec "$NETNS_SWITCH" nft list chain bridge netns_hosts lossy |
    awk '/counter packets/ { for (i = 1; i <= NF; i++) if ($i == "packets") n += $(i + 1) } END { print n + 0 }'
}

# netns_hosts_mcast_count: multicast frames that have entered the switch from any host.
netns_hosts_mcast_count() {
  ip netns exec "$NETNS_SWITCH" nft list counter bridge netns_hosts mcast |
    awk '/packets/ { for (i = 1; i <= NF; i++) if ($i == "packets") print $(i + 1) }'
}

# netns_hosts_mcast_control HOST: sends one UDP datagram to 239.255.0.1:7400 (the RTPS SPDP
# group) from HOST, so a test can show that netns_hosts_mcast_count sees multicast at all.
netns_hosts_mcast_control() {
  netns_hosts_exec "$1" python3 -c '
import socket
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
s.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 1)
s.sendto(b"netns_hosts control", ("239.255.0.1", 7400))'
}

# netns_hosts_destroy: ends every process inside the hosts and removes every namespace
# (idempotent; installed as an exit hook below).
netns_hosts_destroy() {
  $NETNS_CREATED || return 0
  local h
  for h in "${NETNS_HOSTS[@]}"; do
    _netns_kill_all "${NETNS_PREFIX}-$h"
    ip netns del "${NETNS_PREFIX}-$h" 2>/dev/null || true
  done
  ip netns del "$NETNS_SWITCH" 2>/dev/null || true
  NETNS_HOSTS=()
  NETNS_CREATED=false
}

# Removal on every exit: with lib.sh, as one of its cleanup hooks; alone, by its own trap. A
# signal (ctest's timeout, ^C) becomes an exit, so the hooks run then too.
if declare -F add_cleanup >/dev/null; then
  add_cleanup netns_hosts_destroy
else
  trap netns_hosts_destroy EXIT
fi
trap 'exit 143' TERM
trap 'exit 130' INT
trap 'exit 129' HUP
