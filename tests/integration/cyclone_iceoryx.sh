#!/usr/bin/env bash
# cyclone_iceoryx.sh CASE: Cyclone DDS's iceoryx shared memory and the RouDi that tandem launch
# runs for it (qos/vendor/cyclonedds.json, components/app/src/roudi.hpp).
#   startup  3 processes (cyclonedds_probe mesh, $PROBE) each write one keyed transient-local
#            Progress sample and wait for the other two, 3 times with iceoryx and 3 times without.
#            Without iceoryx every process must see all three. With iceoryx, Debian's Cyclone
#            0.10.2 loses start-up samples (a reader's iceoryx subscriber gets the writer's
#            history before discovery knows the writer, and drops it; the writer counts the
#            reader as served): then the vendor file must keep shared memory off by default.
#   carries  once connected, samples between two processes go through iceoryx: lo of a network
#            namespace of their own carries 8000 samples' packets over UDP, mostly discovery with it.
#   roudi    tandem launch with TANDEM_ICEORYX=on starts iox-roudi with the run's config;
#            the launcher killed with SIGKILL takes RouDi down and leaves no RouDi socket or
#            segment; a RouDi killed during a run fails the run, naming it, and is cleaned up;
#            a RouDi that already runs is used and left running; TANDEM_SHARED_MEMORY=off
#            starts none.
# Needs iox-roudi (Debian package iceoryx) and no RouDi of someone else running (else: skipped, 77).
source "$(dirname "$0")/lib.sh"
case_name="$1"
ROUDI=/usr/bin/iox-roudi
[ -x "$ROUDI" ] || fail "$ROUDI missing (Debian package iceoryx, deploy/install-deps.sh)"
roudi_answers() { python3 -c 'import socket,sys; s=socket.socket(socket.AF_UNIX,socket.SOCK_DGRAM)
try: s.connect("/tmp/roudi")
except OSError: sys.exit(1)' ; }
if roudi_answers; then echo "a RouDi already runs on this machine: skipped"; exit 77; fi
acquire_domain
export TANDEM_TEST_DOMAIN=$DOMAIN
my_roudi=""
# Debian's RouDi, stopped, sends SIGTERM to the processes still registered and aborts on an
# assertion when one is gone already, leaving its segments and sockets: removed here, as the
# launcher does (components/app/src/roudi.cpp).
stop_my_roudi() {
  if [ -n "$my_roudi" ]; then
    kill "$my_roudi" 2>/dev/null || true
    wait "$my_roudi" 2>/dev/null || true
    rm -f /dev/shm/iceoryx_mgmt "/dev/shm/$(id -un)" /tmp/roudi /tmp/roudi.lock /tmp/iox-unique-roudi.lock
  fi
  my_roudi=""
}
add_cleanup stop_my_roudi
# iceoryx leaves a killed process's runtime socket in /tmp: the probes' go with the test.
remove_probe_sockets() { for c in $(cat "$WORK/probe-pids" 2>/dev/null); do rm -f /tmp/iceoryx_rt_"$c"_*; done; }
add_cleanup remove_probe_sockets
start_my_roudi() {
  "$ROUDI" -m off -l warning >"$WORK/roudi.log" 2>&1 &
  my_roudi=$!
  for _ in $(seq 1 100); do roudi_answers && return 0; sleep 0.1; done
  cat "$WORK/roudi.log"; fail "iox-roudi did not answer within 10 s"
}
roudi_leftovers() { ls -d /dev/shm/iceoryx_mgmt /tmp/roudi /tmp/roudi.lock 2>/dev/null || true; }

mesh_round() {  # mesh_round TAG [--iceoryx]: prints how many of the 3 processes saw all 3
  local tag="$1" ok=0 pids=()
  shift
  for i in 0 1 2; do
    (sleep 30 | "${PROBE:?}" mesh --id "$i" --expect 3 --timeout-ms 5000 "$@" >"$WORK/mesh-$tag-$i.txt" 2>&1) &
    pids+=($!)
  done
  PIDS+=("${pids[@]}")
  for _ in $(seq 1 100); do
    ok=$(cat "$WORK"/mesh-"$tag"-*.txt 2>/dev/null | grep -c "^SEEN-ALL" || true)
    fails=$(cat "$WORK"/mesh-"$tag"-*.txt 2>/dev/null | grep -c "^FAIL" || true)
    [ $((ok + fails)) -ge 3 ] && break
    sleep 0.1
  done
  for p in "${pids[@]}"; do
    for c in $(pgrep -P "$p" || true); do echo "$c" >>"$WORK/probe-pids"; done
    pkill -P "$p" 2>/dev/null || true
    kill "$p" 2>/dev/null || true
  done
  wait "${pids[@]}" 2>/dev/null || true
  echo "$ok"
}

if [ "$case_name" = startup ]; then
  plain=0 shm=0
  for r in 1 2 3; do plain=$((plain + $(mesh_round "udp$r"))); done
  [ "$plain" = 9 ] || { cat "$WORK"/mesh-udp*.txt; fail "without iceoryx only $plain of 9 processes saw all samples"; }
  start_my_roudi
  for r in 1 2 3; do shm=$((shm + $(mesh_round "shm$r" --iceoryx))); done
  stop_my_roudi
  default=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['shared_memory'])" "$SRC/qos/vendor/cyclonedds.json")
  echo "without iceoryx: 9 of 9 processes saw every start-up sample; with iceoryx: $shm of 9"
  if [ "$shm" != 9 ]; then
    grep -h FAIL "$WORK"/mesh-shm*.txt | sort | uniq -c
    [ "$default" = off ] || fail "iceoryx loses start-up samples, but qos/vendor/cyclonedds.json turns it on by default"
    echo "iceoryx loses start-up samples: the default (shared_memory: off) must stay"
  else
    echo "iceoryx lost no start-up sample in these rounds (shared_memory default: $default)"
  fi
  exit 0
fi

if [ "$case_name" = carries ]; then
  # A writer and a reader process in a network namespace of their own: 8000 volatile samples
  # 0.25 ms apart, once over UDP and once with iceoryx; lo's transmitted packets meanwhile.
  [ "$(id -u)" = 0 ] || { echo "needs root for a network namespace: skipped"; exit 77; }
  ns="tandem-iox-$$"
  ip netns add "$ns" || fail "ip netns add"
  del_ns() { ip netns del "$ns" 2>/dev/null || true; }
  add_cleanup del_ns
  ip netns exec "$ns" ip link set lo up
  lo_tx() { ip netns exec "$ns" cat /sys/class/net/lo/statistics/tx_packets; }
  start_my_roudi
  exchange() {  # exchange TAG [--iceoryx]: prints lo's packets during the exchange
    local tag="$1" before after
    shift
    before=$(lo_tx)
    (sleep 60 | ip netns exec "$ns" "$PROBE" stream-read --count 8000 --timeout-ms 20000 "$@" >"$WORK/$tag-r.txt" 2>&1) &
    local rp=$!
    (sleep 60 | ip netns exec "$ns" "$PROBE" stream-write --count 8000 --timeout-ms 20000 "$@" >"$WORK/$tag-w.txt" 2>&1) &
    local wp=$!
    PIDS+=($rp $wp)
    for _ in $(seq 1 300); do
      grep -q "^WROTE" "$WORK/$tag-w.txt" 2>/dev/null && grep -q "^GOT" "$WORK/$tag-r.txt" 2>/dev/null && break
      grep -q "^FAIL" "$WORK/$tag-r.txt" "$WORK/$tag-w.txt" 2>/dev/null && break
      sleep 0.1
    done
    after=$(lo_tx)
    for p in $rp $wp; do
      for c in $(pgrep -P "$p" || true); do echo "$c" >>"$WORK/probe-pids"; done
      pkill -P "$p" 2>/dev/null || true
    done
    wait $rp $wp 2>/dev/null || true
    grep "^GOT" "$WORK/$tag-r.txt" >&2 || { cat "$WORK/$tag-r.txt" "$WORK/$tag-w.txt" >&2; fail "$tag: the reader did not get its samples"; }
    echo $((after - before))
  }
  udp=$(exchange udp)
  shm=$(exchange shm --iceoryx)
  stop_my_roudi
  echo "8000 samples between two processes: lo tx +$udp packets over UDP, +$shm with iceoryx"
  [ "$udp" -ge 8000 ] || fail "control: over UDP every sample is a datagram on lo, but lo sent only $udp"
  [ $((shm * 3)) -lt "$udp" ] || fail "with iceoryx lo sent $shm packets against $udp over UDP: the samples did not go through iceoryx"
  exit 0
fi

[ "$case_name" = roudi ] || fail "unknown case $case_name"
launch_bg() {  # launch_bg DIR: a per-component Cyclone launch with iceoryx, in the background
  TANDEM_ICEORYX=on "$TANDEM" launch "$SRC/deploy/per-component.json" --scenario "$SRC/scenarios/figure-eight.json" \
    --dds cyclonedds --domain "$DOMAIN" --duration-s 5 --runs-dir "$1" --name run --no-progress >"$1.log" 2>&1 &
  launcher=$!
  PIDS+=($launcher)
  for _ in $(seq 1 200); do
    [ "$(pgrep -P "$launcher" -f -- " run " | wc -l)" -ge 8 ] && return 0
    sleep 0.1
  done
  cat "$1.log"; fail "the launcher did not start its 8 processes"
}
roudi_of() { pgrep -f -- "iox-roudi -c $1/run/roudi.toml" || true; }

# 1. Started for the run; the launcher killed: RouDi gets SIGTERM (it cannot outlive the
#    launcher) and removes its socket and segments.
launch_bg "$WORK/a"
grep -q "iox-roudi started" "$WORK/a.log" || { cat "$WORK/a.log"; fail "the launcher did not start iox-roudi"; }
grep -q "^\[\[segment.mempool\]\]" "$WORK/a/run/roudi.toml" || fail "no mempools in the run's RouDi config"
r=$(roudi_of "$WORK/a"); [ -n "$r" ] || fail "no iox-roudi runs with the run's config"
kids_a=$(pgrep -P "$launcher" -f -- " run " || true)
kill -9 "$launcher"
for _ in $(seq 1 100); do [ -z "$(roudi_of "$WORK/a")" ] && ! roudi_answers && [ -z "$(roudi_leftovers)" ] && break; sleep 0.1; done
[ -z "$(roudi_of "$WORK/a")" ] || fail "iox-roudi outlived the killed launcher"
[ -z "$(roudi_leftovers)" ] || fail "left behind after the killed launcher: $(roudi_leftovers)"
echo "launcher killed: RouDi ended and left nothing"
for _ in $(seq 1 100); do [ -z "$(pgrep -f -- "--runs-dir $WORK/a " || true)" ] && break; sleep 0.1; done

# 2. RouDi killed during the run: the run fails at once, naming it; its files are removed.
launch_bg "$WORK/b"
r=$(roudi_of "$WORK/b"); [ -n "$r" ] || fail "no iox-roudi for the second run"
kids=$(pgrep -P "$launcher" -f -- " run " || true)
kill_expecting_launcher_failure "$r" 20 RouDi
grep -q "iox-roudi (the shared-memory daemon of the run) was killed by signal" "$WORK/b.log" ||
  { cat "$WORK/b.log"; fail "the launcher does not name the killed RouDi"; }
[ -z "$(roudi_leftovers)" ] || fail "left behind after RouDi was killed: $(roudi_leftovers)"
# The runtime sockets of this run's processes, and of the first run's (its launcher was killed).
for k in $kids $kids_a; do
  ! ls /tmp/iceoryx_rt_"$k"_* >/dev/null 2>&1 || fail "the runtime socket of process $k is left in /tmp"
done
echo "RouDi killed: the run failed naming it, nothing left"

# 3. A RouDi that runs already is used and left running.
start_my_roudi
launch_bg "$WORK/c"
grep -q "shared memory through iceoryx (RouDi at" "$WORK/c.log" || { cat "$WORK/c.log"; fail "the launcher did not use the running RouDi"; }
[ -z "$(roudi_of "$WORK/c")" ] || fail "the launcher started a second RouDi"
kill -INT "$launcher"
wait "$launcher" || true
kill -0 "$my_roudi" 2>/dev/null || fail "the launcher stopped a RouDi it did not start"
roudi_answers || fail "the running RouDi no longer answers after the launch"
stop_my_roudi
echo "a running RouDi: used, left running"

# 4. TANDEM_SHARED_MEMORY=off wins over TANDEM_ICEORYX=on: no RouDi, and the run completes on UDP.
TANDEM_ICEORYX=on TANDEM_SHARED_MEMORY=off "$TANDEM" launch "$SRC/deploy/per-component.json" \
  --scenario "$SRC/scenarios/figure-eight.json" --dds cyclonedds --domain "$DOMAIN" --duration-s 1 \
  --runs-dir "$WORK/d" --name run --no-progress >"$WORK/d.log" 2>&1 || { cat "$WORK/d.log"; fail "the UDP run failed"; }
! grep -q "shared memory through iceoryx" "$WORK/d.log" || fail "iceoryx in spite of TANDEM_SHARED_MEMORY=off"
[ ! -e "$WORK/d/run/roudi.toml" ] && ! roudi_answers || fail "a RouDi was started in spite of TANDEM_SHARED_MEMORY=off"
echo "TANDEM_SHARED_MEMORY=off: no RouDi, the run completed"
