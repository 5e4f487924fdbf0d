#!/usr/bin/env bash
# tandem campaign --executor slurm against a real single-node Slurm cluster this test starts
# (tests/campaign/slurm_lib.sh; MaxArraySize lowered to 4), with a 6-point campaign (payload
# mass x constant wind, 10 s runs, in-process local transport):
#  1. the local engine runs it (reference); --dry-run writes the job script and submits nothing;
#  2. the Slurm engine runs it: 6 points > MaxArraySize 4, so 3 array tasks of 2 points
#     (packing); the collect job (afterok) writes campaign.json and campaign.md, which equal
#     the local engine's byte for byte (every point's final digest among them);
#  3. again, with a task cancelled (scancel) while it runs: collect reports its points without
#     a result and exits 2; --resubmit-failed submits only those, and the campaign completes,
#     again equal to the local engine's.
source "$(dirname "${BASH_SOURCE[0]}")/../integration/lib.sh"
source "$(dirname "${BASH_SOURCE[0]}")/slurm_lib.sh"
cd "$WORK"
SLURM_MAX_ARRAY_SIZE=4 start_slurm_cluster

python3 - "$SRC" "$WORK/mini.json" <<'PY'
import json, sys
src, out = sys.argv[1], sys.argv[2]
json.dump({
    "name": "mini", "scenario": f"{src}/scenarios/figure-eight.json", "deploy": f"{src}/deploy/single-process.json",
    "duration_s": 10.0, "dds": "local", "workers": 2, "run_timeout_s": 600,
    "parameters": [{"path": "payload.mass_kg", "values": [1.5, 2.0, 3.0]}, {"name": "wind_km_h", "values": [0, 30]}],
    "set": {"wind.windows": [], "wind.constant_v_world_m_s": ["=wind_km_h * (1000 / 3600)", 0.0, 0.0]},
    "measures": [{"name": "d_max_m", "summary": "distance_d_m.whole_run.max"},
                 {"name": "d_min_m", "summary": "distance_d_m.whole_run.min"}]}, open(out, "w"))
PY

t0=$(date +%s.%N)
"$TANDEM" campaign mini.json --out "$WORK/local" --no-progress > local.txt 2>&1 || { cat local.txt; fail "local engine"; }
t1=$(date +%s.%N)
python3 -c "import json,sys; j=json.load(open(sys.argv[1])); assert len(j['points'])==6 and all(p['completed'] and p['final_digest'] for p in j['points']), j['points']; assert len({p['final_digest'] for p in j['points']})==6" \
  "$WORK/local/campaign.json" || fail "the local campaign must complete 6 distinct points"

# Submit and wait for the array and its collect job; prints "ARRAY COLLECT".
submit() {
  "$TANDEM" campaign mini.json --executor slurm --out "$1" "${@:2}" > "$1.submit.txt" 2>&1 \
    || { cat "$1.submit.txt"; fail "submit to slurm ($*)"; }
  sed -n 's/^submitted array job \([0-9]*\) and collect job \([0-9]*\).*/\1 \2/p' "$1.submit.txt"
}

# --dry-run: the script and the commands, nothing submitted.
"$TANDEM" campaign mini.json --executor slurm --dry-run --out "$WORK/dry" > dry.txt 2>&1 || { cat dry.txt; fail "dry run"; }
grep -q "^dry run: would submit" dry.txt && [ -x "$WORK/dry/slurm/submit-1.sbatch" ] || { cat dry.txt; fail "the dry run must write the script"; }
[ -z "$(squeue -h -o %i)" ] && [ ! -e "$WORK/dry/slurm/submissions.json" ] || fail "the dry run submitted something"
bash -n "$WORK/dry/slurm/submit-1.sbatch" || fail "the job script is not valid bash"

# 2. Packed: 6 points, MaxArraySize 4 -> 3 tasks of 2.
read -r AJ CJ <<<"$(submit "$WORK/slurm1")"
[ -n "$CJ" ] || { cat "$WORK/slurm1.submit.txt"; fail "no job ids"; }
grep -q "6 point(s) in 3 array task(s), 2 per task (MaxArraySize 4)" "$WORK/slurm1.submit.txt" \
  || { cat "$WORK/slurm1.submit.txt"; fail "expected the 6 points packed into 3 tasks"; }
grep -q -- "--array=0-2" "$WORK/slurm1/slurm/submit-1.sbatch" || fail "array range"
wait_jobs 300 "$AJ" "$CJ"
t2=$(date +%s.%N)
[ -s "$WORK/slurm1/campaign.json" ] || { cat "$WORK"/slurm1/slurm/logs/* 2>/dev/null | tail -20; fail "the collect job wrote no campaign.json"; }
cmp "$WORK/local/campaign.json" "$WORK/slurm1/campaign.json" || { diff "$WORK/local/campaign.json" "$WORK/slurm1/campaign.json" | head; fail "slurm campaign.json differs from local"; }
cmp "$WORK/local/campaign.md" "$WORK/slurm1/campaign.md" || fail "slurm campaign.md differs from local"
# Every point ran on the cluster (its timing says the node), not by the collect job.
[ "$(ls "$WORK"/slurm1/slurm/logs/task-"${AJ}"_*.out | wc -l)" = 3 ] || fail "expected 3 task logs"

# 3. A task cancelled while it runs; then --resubmit-failed.
read -r AJ2 CJ2 <<<"$(submit "$WORK/slurm2" --array-max 1)"
for _ in $(seq 300); do
  [ "$(squeue -h -j "${AJ2}_0" -o %t 2>/dev/null)" = R ] && break
  sleep 0.1
done
scancel "${AJ2}_0"
wait_jobs 300 "$AJ2" "$CJ2"
set +e
"$TANDEM" campaign collect "$WORK/slurm2" > collect2.txt 2>&1
rc=$?
set -e
[ "$rc" = 2 ] || { cat collect2.txt; fail "collect after a cancelled task: expected exit code 2, got $rc"; }
grep -q "p0000 (index 0): no result" "$WORK/slurm2/campaign.md" || { cat "$WORK/slurm2/campaign.md"; fail "the cancelled task's point must be listed"; }
read -r AJ3 CJ3 <<<"$(submit "$WORK/slurm2" --resubmit-failed)"
grep -q "p0000: no result" "$WORK/slurm2.submit.txt" || { cat "$WORK/slurm2.submit.txt"; fail "the resubmission must list the failed points"; }
n_resub=$(sed -n 's/^campaign mini: \([0-9]*\) point(s) in.*/\1/p' "$WORK/slurm2.submit.txt")
[ "$n_resub" -ge 1 ] && [ "$n_resub" -le 2 ] || fail "only the cancelled task's points are resubmitted (got $n_resub)"
wait_jobs 300 "$AJ3" "$CJ3"
cmp "$WORK/local/campaign.json" "$WORK/slurm2/campaign.json" || fail "after --resubmit-failed, campaign.json differs from local"
"$TANDEM" campaign collect "$WORK/slurm2" > /dev/null || fail "collect after the resubmission must succeed"

python3 - "$t0" "$t1" "$t2" <<'PY'
import sys
t0, t1, t2 = map(float, sys.argv[1:])
print(f"6 points x 10 s: local engine {t1 - t0:.1f} s ({6 * 3600 / (t1 - t0):.0f} runs/h), slurm {t2 - t1:.1f} s ({6 * 3600 / (t2 - t1):.0f} runs/h)")
PY
echo "PASS: slurm engine equals the local engine (packed beyond MaxArraySize), a cancelled task is reported and resubmitted"
