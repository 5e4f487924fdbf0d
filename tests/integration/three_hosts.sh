#!/usr/bin/env bash
# three_hosts.sh CASE ...: deploy/three-hosts.json on three network-namespace hosts made by
# netns_hosts.sh (air1 = 10.11.0.1, air2 = 10.11.0.2, ground = 10.11.0.3, the addresses of the
# file), each host running `tandem launch deploy/three-hosts.json --host NAME` in its namespace,
# discovery by unicast peers only.
#
#   digest V1 V2 V3   lock-step, vendors V1/V2/V3 on air1/air2/ground: every component's
#                     per-step digests equal the in-process reference run (digest_run.sh's
#                     fixture), and not one multicast frame reached the switch (with a control
#                     datagram showing that the counter counts)
#   async V           an asynchronous run (real time) completes on all three hosts
#   loss V PERCENT    lock-step with PERCENT % loss each way on air1's link: digests equal the
#                     reference; prints the wall time against the same run without loss
#   cli               launch's errors for a multi-host deployment, outside any namespace
#
# DURATION (default 5) simulated seconds, against digest_run.sh's reference of that duration.
# The files default to the checkout's; another program's run sets them (tests/install/package.sh
# runs the installed package): TANDEM the executable, THREE_HOSTS_DEPLOY the deployment,
# THREE_HOSTS_SCENARIO the scenario, THREE_HOSTS_REFERENCE the reference run's directory (its
# digests/ are compared).
# SECURE=1: every host runs secured (DDS Security, a PKI from `tandem security init` for the
# deployment, shared by the hosts as if copied to each).
source "$(dirname "$0")/lib.sh"
source "$(dirname "$0")/netns_hosts.sh"
case_name="$1"
shift
duration="${DURATION:-5}"
deploy="${THREE_HOSTS_DEPLOY:-$SRC/deploy/three-hosts.json}"
scenario="${THREE_HOSTS_SCENARIO:-$SRC/scenarios/figure-eight.json}"
ref_dir="${THREE_HOSTS_REFERENCE:-${TANDEM_BINARY_DIR:?}/integration-runs/reference-local-jacobi-${duration}s}"

if [ "$case_name" = cli ]; then
  # Outside the namespaces: the file's addresses are not this machine's.
  out=$("$TANDEM" launch "$deploy" --scenario "$scenario" --duration-s 1 --runs-dir "$WORK/runs" 2>&1) &&
    fail "launch without --host accepted: $out"
  echo "$out" | grep -q "places its processes on hosts air1, air2, ground: on each host, start that host's processes with --host NAME" ||
    fail "unexpected error without --host: $out"
  out=$("$TANDEM" launch "$deploy" --host air1 --scenario "$scenario" --duration-s 1 --runs-dir "$WORK/runs" 2>&1) &&
    fail "launch --host air1 accepted on a machine without 10.11.0.1: $out"
  echo "$out" | grep -q "host 'air1' has interface 10.11.0.1, which is not an address of this machine" ||
    fail "unexpected error for a host that is not here: $out"
  out=$("$TANDEM" launch "$deploy" --host air3 --scenario "$scenario" --duration-s 1 --runs-dir "$WORK/runs" 2>&1) &&
    fail "launch --host air3 accepted: $out"
  echo "$out" | grep -q "no host named 'air3' (hosts: air1, air2, ground)" || fail "unexpected error for an unknown host: $out"
  out=$("$TANDEM" launch "$SRC/deploy/per-component.json" --host air1 --scenario "$scenario" --duration-s 1 \
    --runs-dir "$WORK/runs" 2>&1) && fail "launch --host accepted for a deployment without hosts: $out"
  echo "$out" | grep -q "names no hosts" || fail "unexpected error for --host without hosts: $out"
  [ ! -d "$WORK/runs" ] || fail "a refused launch left a run directory behind"
  echo "launch errors name the deployment, the host and the remedy"
  exit 0
fi

netns_hosts_require
acquire_domain
netns_hosts_create air1=10.11.0.1 air2=10.11.0.2 ground=10.11.0.3
HOSTS=(air1 air2 ground)
secure_args=()
if [ "${SECURE:-0}" = 1 ]; then
  "$TANDEM" security init "$WORK/pki" --deploy "$deploy" >/dev/null || fail "security init"
  secure_args=(--secure "$WORK/pki")
fi

# run_hosts DIR MODE V1 V2 V3: one launcher per host, started together; waits for all. Each
# host writes its own DIR/<host>/run (as separate machines would). Sets WALL_S.
run_hosts() {
  local dir="$1" mode="$2"
  shift 2
  local vendors=("$@") pids=() i rc=0 t0 t1
  t0=$(date +%s%N)
  for i in 0 1 2; do
    netns_hosts_exec "${HOSTS[$i]}" "$TANDEM" launch "$deploy" --host "${HOSTS[$i]}" --scenario "$scenario" \
      --dds "${vendors[$i]}" --domain "$DOMAIN" --mode "$mode" --duration-s "$duration" \
      --runs-dir "$dir/${HOSTS[$i]}" --name run --no-progress "${secure_args[@]}" >"$dir.${HOSTS[$i]}.log" 2>&1 &
    pids+=("$!")
    PIDS+=("$!")
  done
  for i in 0 1 2; do
    wait "${pids[$i]}" || rc=1
  done
  t1=$(date +%s%N)
  WALL_S=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", (b - a) / 1e9 }')
  if [ "$rc" -ne 0 ]; then
    for h in "${HOSTS[@]}"; do
      echo "---- $h"
      cat "$dir.$h.log"
    done
  fi
  return "$rc"
}

# run_lockstep DIR V1 V2 V3: run_hosts in lock-step, retried once, loudly, when a host with
# Fast DDS stalled (the Fast DDS 2.9.1 defect digest_run.sh describes); then merges the hosts'
# digests into DIR/all.
run_lockstep() {
  local dir="$1"
  shift
  mkdir -p "$dir"
  if ! run_hosts "$dir" lockstep "$@"; then
    if [[ " $* " != *" fastdds "* ]] || ! cat "$dir".*.log | grep -q "run aborted: stalled for"; then
      fail "three-host lock-step run failed ($*)"
    fi
    echo "RETRY: a Fast DDS host stalled (see above); running once more"
    rm -rf "$dir" "$dir".*.log
    mkdir -p "$dir"
    run_hosts "$dir" lockstep "$@" || fail "three-host lock-step run failed twice ($*)"
  fi
  mkdir -p "$dir/all/digests"
  for h in "${HOSTS[@]}"; do
    cp "$dir/$h/run/digests/"*.u64 "$dir/all/digests/"
  done
  grep -h "done:" "$dir".*.log || true
}

# The run must not have put a single multicast frame on the links; then a control datagram
# must be counted, or the check above proves nothing.
check_no_multicast() {
  local n
  n=$(netns_hosts_mcast_count)
  [ "$n" = 0 ] || fail "$n multicast frames reached the switch during the run"
  netns_hosts_mcast_control air1
  n=$(netns_hosts_mcast_count)
  [ "$n" -ge 1 ] || fail "control: a multicast datagram from air1 was not counted at the switch"
  echo "multicast frames on the links during the run: 0 (control datagram counted: $n)"
}

case "$case_name" in
  digest)
    [ -d "$ref_dir/digests" ] || fail "no reference run in $ref_dir"
    run_lockstep "$WORK/run" "$1" "$2" "$3"
    compare_digests "$ref_dir" "$WORK/run/all"
    [ "$(ls "$WORK/run/all/digests" | wc -l)" = 8 ] || fail "expected the digests of 8 components"
    check_no_multicast
    echo "three hosts ($1 / $2 / $3): wall ${WALL_S} s for ${duration} simulated s"
    ;;
  async)
    mkdir -p "$WORK/run"
    run_hosts "$WORK/run" async "$1" "$1" "$1" || fail "three-host async run failed"
    grep -h "done:" "$WORK"/run.*.log
    summary="$WORK/run/ground/run/summary.json"
    grep -q '"exit": "done"' "$summary" || fail "the monitor's summary does not say done"
    rows=$(($(wc -l <"$WORK/run/ground/run/timeseries.csv") - 1))
    min_rows=$(awk -v d="$duration" 'BEGIN { printf "%d", d * 60 * 0.8 }')
    [ "$rows" -ge "$min_rows" ] || fail "timeseries.csv has $rows rows, expected at least $min_rows"
    check_no_multicast
    echo "three hosts async ($1): $rows rows, wall ${WALL_S} s"
    ;;
  loss)
    [ -d "$ref_dir/digests" ] || fail "no reference run in $ref_dir"
    vendor="$1" pct="$2"
    run_lockstep "$WORK/clean" "$vendor" "$vendor" "$vendor"
    clean_s="$WALL_S"
    compare_digests "$ref_dir" "$WORK/clean/all"
    netns_hosts_loss air1 "$pct"
    run_lockstep "$WORK/lossy" "$vendor" "$vendor" "$vendor"
    lossy_s="$WALL_S"
    dropped=$(netns_hosts_dropped)
    netns_hosts_loss air1 0
    [ "$dropped" -gt 0 ] || fail "the loss rule dropped nothing"
    compare_digests "$ref_dir" "$WORK/lossy/all"
    echo "loss $pct % each way on air1's link ($vendor): $dropped frames dropped; wall ${clean_s} s without," \
      "${lossy_s} s with loss: x$(awk -v a="$clean_s" -v b="$lossy_s" 'BEGIN { printf "%.2f", b / a }')" \
      "(${duration} simulated s, load $(cut -d' ' -f1-3 /proc/loadavg))"
    ;;
  *)
    fail "unknown case '$case_name'"
    ;;
esac
