#!/usr/bin/env bash
# netns_hosts_selftest.sh: the namespace harness removes what it made, whatever way its user
# ends: a normal exit, a failing command under `set -e`, and SIGTERM (ctest's timeout) while a
# process runs inside a host. Each case runs a child shell that sources netns_hosts.sh, makes two
# hosts, starts a long sleep inside one, and ends; afterwards no namespace of its prefix and no
# process it started may remain.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
source "$here/netns_hosts.sh"  # for netns_hosts_require only; this shell makes no hosts
netns_hosts_require
work="$(mktemp -d /tmp/tandem-netns-selftest.XXXXXX)"
trap 'rm -rf "$work"' EXIT

child() {  # child ENDING: runs in the background, prints its prefix and the inner pid to files
  local ending="$1"
  exec bash -c '
    set -euo pipefail
    source "'"$here"'/netns_hosts.sh"
    netns_hosts_create a=10.99.0.1 b=10.99.0.2
    echo "$NETNS_PREFIX" > "'"$work"'/prefix"
    netns_hosts_exec a sleep 300 &
    echo $! > "'"$work"'/inner"
    # the inner sleep runs inside namespace a
    for i in $(seq 50); do [ -n "$(ip netns pids "$NETNS_PREFIX-a")" ] && break; sleep 0.1; done
    [ -n "$(ip netns pids "$NETNS_PREFIX-a")" ] || { echo "sleep never ran in a"; exit 3; }
    touch "'"$work"'/ready"
    case "'"$ending"'" in
      exit) exit 0 ;;
      fail) false ;;
      term) wait ;;  # on the sleep in a, as the tests wait: a trapped signal interrupts wait
    esac'
}

for ending in exit fail term; do
  rm -f "$work/prefix" "$work/inner" "$work/ready"
  child "$ending" &
  pid=$!
  for i in $(seq 100); do [ -f "$work/ready" ] && break; sleep 0.1; done
  [ -f "$work/ready" ] || { echo "FAIL: $ending: the child never got ready"; exit 1; }
  prefix=$(cat "$work/prefix")
  inner=$(cat "$work/inner")
  [ "$ending" = term ] && kill -TERM "$pid"
  rc=0
  wait "$pid" || rc=$?
  left=$(ip netns list | awk '{print $1}' | grep "^${prefix}-" || true)
  [ -z "$left" ] || { echo "FAIL: $ending (rc $rc): namespaces left: $left"; exit 1; }
  if kill -0 "$inner" 2>/dev/null; then
    echo "FAIL: $ending: the process started inside host a is still running"
    exit 1
  fi
  echo "$ending (rc $rc): namespaces of $prefix removed, process inside ended"
done
