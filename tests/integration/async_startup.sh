#!/usr/bin/env bash
# async_startup.sh DDS: a one-process-per-component asynchronous run starts calmly, and its
# summary counts the stale, deadline-missed and rejected inputs of every process.
#
# No component may act on an input it has not received: until every needed input has arrived
# it holds its initial state (dds-runtime.md B.2: async streams are volatile, so a process
# that matched late has not seen the others' step-0 frames). Before the fix, vehicle 2 moved
# from x = 5.0 to 1.0 m within the first second (a hook state at the origin) and the monitor
# reported a detection of the static obstacle at t = 0.7 s.
source "$(dirname "$0")/lib.sh"
dds="$1"
acquire_domain
"$TANDEM" launch "$SRC/deploy/per-component.json" --scenario "$SRC/scenarios/figure-eight.json" --dds "$dds" \
  --mode async --rtf 1 --duration-s 4 --domain "$DOMAIN" --runs-dir "$WORK/runs" --name run --no-progress \
  >"$WORK/out.txt" 2>&1 || { cat "$WORK/out.txt"; fail "launch failed"; }
csv="$WORK/runs/run/timeseries.csv"
summary="$WORK/runs/run/summary.json"
[ -s "$csv" ] || fail "no timeseries.csv"
# Bound: in the calm in-process lock-step run the largest x-y displacement in the first 2 s is
# 0.40 m (the formation spreads slowly from d = 2 m); 1 m leaves room for the
# asynchronous run's jitter and is 4 m below the defect.
awk -F, -v bound=1.0 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
  $col["t_s"] <= 2.0 {
    n++
    dx1 = $col["v1_x_m"] - 7.0; dy1 = $col["v1_y_m"] - 2.0
    dx2 = $col["v2_x_m"] - 5.0; dy2 = $col["v2_y_m"] - 2.0
    dxp = $col["payload_x_m"] - 6.0; dyp = $col["payload_y_m"] - 2.0
    m = sqrt(dx1*dx1 + dy1*dy1); if (sqrt(dx2*dx2 + dy2*dy2) > m) m = sqrt(dx2*dx2 + dy2*dy2)
    if (sqrt(dxp*dxp + dyp*dyp) > m) m = sqrt(dxp*dxp + dyp*dyp)
    if (m > worst) { worst = m; at = $col["t_s"] }
  }
  END {
    if (n < 30) { printf "only %d samples in the first 2 s\n", n; exit 1 }
    printf "largest x-y displacement in the first 2 s: %.3f m at t = %.3f s (%d samples)\n", worst, at, n
    exit worst > bound
  }' "$csv" || fail "the formation was flung at start"
python3 - "$summary" "$SRC/deploy/per-component.json" "$WORK/out.txt" <<'PY' || fail "summary check"
import json, re, sys
s = json.load(open(sys.argv[1]))
# Counts from every process: tandem launch merged each process's own file into the
# summary, every process of the deployment and none missing; the totals are their sums.
ai = s["async_inputs"]
processes = [p["name"] for p in json.load(open(sys.argv[2]))["processes"]]
assert ai["merged_by"] == "tandem launch", ai["merged_by"]
assert ai["processes_missing"] == [] and ai["processes_unreadable"] == {}, ai
assert sorted(ai["by_process"]) == sorted(processes), sorted(ai["by_process"])
printed = {p: {"stale_iterations": 0, "deadline_misses": 0, "samples_rejected": 0, "readers": set(), "lines": 0} for p in processes}
for m in re.finditer(r"^\[(\S+)\] async: input (\S+) (\S+)(?: key \d+)?: (\d+) stale iterations, (\d+) deadline misses, (\d+) samples rejected$",
                     open(sys.argv[3]).read(), re.M):
    p = printed[m.group(1)]
    p["lines"] += 1
    p["stale_iterations"] += int(m.group(4))
    if (m.group(2), m.group(3)) not in p["readers"]:  # deadline and rejected are per reader, all keys
        p["readers"].add((m.group(2), m.group(3)))
        p["deadline_misses"] += int(m.group(5))
        p["samples_rejected"] += int(m.group(6))
# The printed lines are compared for information only (NOTE lines): the assertions are on the
# merged files.
for name in processes:
    got, want = ai["by_process"][name], printed[name]
    for k in ("stale_iterations", "deadline_misses", "samples_rejected"):
        if got[k] != want[k]:
            print(f"NOTE: {name} {k}: summary {got[k]}, the process printed {want[k]}")
for k in ("stale_iterations", "deadline_misses", "samples_rejected"):
    assert ai[k] == sum(ai["by_process"][p][k] for p in processes), k
others = sum(ai["by_process"][p]["stale_iterations"] + ai["by_process"][p]["deadline_misses"] for p in processes if p != "monitor")
print(f"async inputs, {len(processes)} processes: {ai['stale_iterations']} stale iterations, {ai['deadline_misses']} deadline misses, "
      f"{ai['samples_rejected']} rejected; {others} of the stale and missed from processes other than the monitor's")
det = s["obstacle_detections"]
assert not det, f"detections in a 4 s run (the static obstacle is 5 m away): {det}"
st = s["async_startup"]
print("start-up:", json.dumps(st))
assert st["all_inputs_after_s"] is not None and st["all_inputs_after_s"] >= 0, st
PY
grep -E "start-up" "$WORK/out.txt" | head -20
