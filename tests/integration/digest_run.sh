#!/usr/bin/env bash
# digest_run.sh NAME HOW DEPLOY DDS (HOW: run = one process, launch = tandem launch): runs the first DURATION (default 20) s of figure-eight.json
# in lock-step with that placement and vendor, and compares every component's per-step digest
# with the in-process reference run (local transport) made by the same script with DDS=local.
# COUPLING (default jacobi) sets lockstep.coupling; each coupling has its own reference.
# SECURE=1 runs it with DDS Security (a PKI from `tandem security init` for that deployment).
source "$(dirname "$0")/lib.sh"
name="$1" how="$2" deploy="$3" dds="$4"
duration="${DURATION:-20}"
coupling="${COUPLING:-jacobi}"
ref_dir="${TANDEM_BINARY_DIR:?}/integration-runs/reference-local-${coupling}-${duration}s"
acquire_domain
secure_args=()
if [ "${SECURE:-0}" = 1 ]; then
  "$TANDEM" security init "$WORK/pki" --deploy "$SRC/deploy/$deploy" >/dev/null || fail "security init"
  secure_args=(--secure "$WORK/pki")
fi
# A run that has not ended after RUN_BOUND_S (default 600; a 20 s run takes 2-70 s on 2 cores,
# 290 s at a load average of 24) is a hang: its stacks are printed and the test fails.
run() {
  local runs_dir="$1"
  if [ "$how" = run ]; then
    bounded "${RUN_BOUND_S:-600}" "$TANDEM" run --scenario "$SRC/scenarios/figure-eight.json" --deploy "$SRC/deploy/$deploy" --dds "$dds" \
      --domain "$DOMAIN" --duration-s "$duration" --runs-dir "$runs_dir" --name run --no-progress \
      --set "lockstep.coupling=$coupling" "${secure_args[@]}"
  else
    bounded "${RUN_BOUND_S:-600}" "$TANDEM" launch "$SRC/deploy/$deploy" --scenario "$SRC/scenarios/figure-eight.json" --dds "$dds" \
      --domain "$DOMAIN" --duration-s "$duration" --runs-dir "$runs_dir" --name run --no-progress \
      --set "lockstep.coupling=$coupling" "${secure_args[@]}"
  fi
}
if [ "$name" = reference ]; then
  rm -rf "$ref_dir"
  run "$(dirname "$ref_dir")/tmp-ref" >"$WORK/out.txt" 2>&1 || { cat "$WORK/out.txt"; fail "reference run failed"; }
  mv "$(dirname "$ref_dir")/tmp-ref/run" "$ref_dir"
  rm -rf "$(dirname "$ref_dir")/tmp-ref"
  ls "$ref_dir/digests"
  exit 0
fi
[ -d "$ref_dir/digests" ] || fail "no reference run in $ref_dir"
# No retry: a stall (the Fast DDS 2.9.1 one included, tests/stress/fastdds_stall.py) fails the
# test like any other failure or digest difference.
run "$WORK/runs" >"$WORK/out.txt" 2>&1 || { cat "$WORK/out.txt"; fail "$name run failed"; }
grep -E "done:|real-time factor" "$WORK/out.txt" | head -3 || true
compare_digests "$ref_dir" "$WORK/runs/run"
