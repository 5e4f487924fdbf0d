#!/usr/bin/env bash
# async_failsafe.sh DDS LAYOUT: an asynchronous run fails safe, and goes on.
#
# Three processes, 20 s of figure-eight.json at real time (the restarted controller needs a few
# seconds to start and join on a loaded machine, and must then command for a while):
#   LAYOUT physics: controller | physics (both helicopters and the cable) | the rest (mission,
#     obstacles, wind, monitor), as deploy/physics-process.json keeps the physics together;
#   LAYOUT split: controller | cable | the rest (both helicopters among them): the stiff hook
#     spring couples two processes at 1 kHz across DDS, which a loaded machine breaks (see the
#     test's registration in CMakeLists.txt).
# During the run:
#  1. the controller process is stopped (SIGSTOP) for 2.5 s: the helicopters' velocity
#     commands go stale beyond their 50 ms deadline, so each holds its position and altitude
#     (hover) and resumes when the commands return;
#  2. the physics process (LAYOUT physics: the vehicle and payload states go stale) or the
#     cable process (LAYOUT split: the payload state and load forces go stale) is stopped for
#     0.5 s: the controller stops commanding and says so (telemetry flag, counted in the
#     summary);
#  3. the controller process is killed (-9) and started again: it rejoins (the RunConfig is
#     transient-local: late-joiner durability), starts at the run's current step, and the run
#     completes.
source "$(dirname "$0")/lib.sh"
dds="$1"
layout="${2:?LAYOUT: physics or split}"
case "$layout" in
  physics) stale_proc=physics; stale_components='["heli1", "heli2", "cable"]'; heli_proc=physics ;;
  split) stale_proc=cable; stale_components='["cable"]'; heli_proc=rest ;;
  *) fail "unknown LAYOUT $layout (physics or split)" ;;
esac
acquire_domain
raise_priority
python3 "$SRC/tests/integration/wakeup_latency.py" 1 "this machine, at the test's priority (load $(cut -d' ' -f1-3 /proc/loadavg))"
python3 - "$SRC/deploy/per-component.json" "$WORK/deploy.json" "$stale_proc" "$stale_components" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
names = [c["name"] for c in d["components"]]
stale_proc, stale_components = sys.argv[3], json.loads(sys.argv[4])
d["name"] = "failsafe-three-processes"
d["recorder_process"] = "rest"  # the monitor's process, as in per-component.json
d["processes"] = [
    {"name": "ctrl", "vendor": "default", "components": ["controller"]},
    {"name": stale_proc, "vendor": "default", "components": stale_components},
    {"name": "rest", "vendor": "default", "components": [n for n in names if n not in ["controller"] + stale_components]},
]
json.dump(d, open(sys.argv[2], "w"), indent=2)
PY
common=(--scenario "$SRC/scenarios/figure-eight.json" --deploy "$WORK/deploy.json" --dds "$dds" --mode async --rtf 1
        --domain "$DOMAIN" --duration-s 20 --runs-dir "$WORK/runs" --name run --run-id 4242 --no-progress --no-digests)
"$TANDEM" run "${common[@]}" --process rest >"$WORK/rest.txt" 2>&1 &
rest=$!; PIDS+=("$rest")
"$TANDEM" run "${common[@]}" --process "$stale_proc" >"$WORK/$stale_proc.txt" 2>&1 &
stale=$!; PIDS+=("$stale")
"$TANDEM" run "${common[@]}" --process ctrl >"$WORK/ctrl.txt" 2>&1 &
ctrl=$!; PIDS+=("$ctrl")
now() { date +%s%N; }
# Wait until the formation is in the air, 3.8 s into the run (it climbs off the ground from
# about 2.3 s). The processes report their start-up only when the run ends and a loaded
# machine starts them late, so watch the monitor's time series (written in blocks, so it lags
# by a few rows) instead of the wall clock.
csv="$WORK/runs/run/timeseries.csv"
airborne() { [[ "$t" =~ ^[0-9.]+$ ]] && awk -v t="$t" 'BEGIN { exit !(t >= 3.8) }'; }
for _ in $(seq 1 1200); do
  t=$( [ -f "$csv" ] && tail -n 2 "$csv" | head -n 1 | cut -d, -f1 || true)
  airborne && break
  sleep 0.05
done
airborne || fail "the run did not reach t = 3.8 s within 60 s (last time series row: ${t:-none})"
t_stop1=$(now); kill -STOP "$ctrl"; sleep 2.5; t_cont1=$(now); kill -CONT "$ctrl"
sleep 2.5
t_stop2=$(now); kill -STOP "$stale"; sleep 0.5; t_cont2=$(now); kill -CONT "$stale"
sleep 2
t_kill=$(now); kill -9 "$ctrl"; wait "$ctrl" 2>/dev/null || true
"$TANDEM" run "${common[@]}" --process ctrl >"$WORK/ctrl2.txt" 2>&1 &
ctrl2=$!; PIDS+=("$ctrl2")
for p in "$rest" "$stale" "$ctrl2"; do
  wait "$p" || { for f in rest "$stale_proc" ctrl ctrl2; do echo "== $f"; tail -n 20 "$WORK/$f.txt"; done; fail "a process failed"; }
done
grep -h "async:\|start-up: every" "$WORK/rest.txt" "$WORK/$stale_proc.txt" "$WORK/ctrl2.txt" | head -30
python3 - "$WORK" "$t_stop1" "$t_cont1" "$t_stop2" "$t_cont2" "$t_kill" "$heli_proc" "$stale_proc" <<'PY' || fail "check"
import csv, json, math, re, sys
work = sys.argv[1]
t_stop1, t_cont1, t_stop2, t_cont2, t_kill = (int(x) for x in sys.argv[2:7])
heli_out = open(f"{work}/{sys.argv[7]}.txt").read()  # the output of the helicopters' process
rest = open(f"{work}/rest.txt").read()
t0 = int(re.search(r"simulated t = 0 at CLOCK_REALTIME (\d+) ns", rest).group(1))
sim = lambda wall_ns: (wall_ns - t0) * 1e-9  # the rest process's simulated time (RTF 1)
rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(open(f"{work}/runs/run/timeseries.csv"))]
def pos(r, i): return [r[f"v{i}_{a}_m"] for a in "xyz"]
def moved(t_a, t_b, i, min_samples=10):
    w = [r for r in rows if t_a <= r["t_s"] <= t_b]
    assert len(w) > min_samples, f"only {len(w)} samples in [{t_a:.2f}, {t_b:.2f}] s"
    return max(math.dist(pos(r, i), pos(w[0], i)) for r in w)
# 2. Stale vehicle or payload state: the controller stopped commanding and said so.
# The controller also stops after its own stop (its receive buffers give it old samples first),
# so the count that proves it is the one of the episode at the stall, not the run's total.
s = json.load(open(f"{work}/runs/run/summary.json"))
ot = s["obstacle_tracks"]
print(f"controller ticks without fresh inputs (summary): {ot['controller_ticks_without_fresh_inputs']}, "
      f"episodes (monitor time, s): {[(round(e['t_s'], 2), round(e['t_last_s'], 2), e['ticks']) for e in ot['controller_inputs_missing_episodes']]}")
# The episode that covers the stop (on the monitor's time axis, which lags the wall clock on a
# loaded machine: up to 1 s later is taken).
stall = [e for e in ot["controller_inputs_missing_episodes"] if e["t_s"] <= sim(t_cont2) + 1.0 and e["t_last_s"] >= sim(t_stop2)]
print(f"the stop of the {sys.argv[8]} process: "
      f"{sim(t_stop2):.2f} to {sim(t_cont2):.2f} s; episodes in it: {stall}")
assert stall and max(e["ticks"] for e in stall) >= 15, \
    "the controller did not report the stale vehicle or payload state (0.5 s stopped: ~24 ticks past the 100 ms max age)"
# 3. The restarted controller rejoined and the run completed.
assert "lost: no progress" in rest and "rejoined" in rest, "the rest process did not see the controller leave and rejoin"
ctrl2 = open(f"{work}/ctrl2.txt").read()
assert "joined a run under way at step" in ctrl2, ctrl2
assert s["exit"] == "done", s["exit"]
join_step = int(re.search(r"joined a run under way at step (\d+)", ctrl2).group(1))
print(f"the restarted controller joined at step {join_step}, {join_step * 1e-3 - sim(t_kill):.2f} s after the kill "
      f"(at {sim(t_kill):.2f} s on the rest process's time axis)")
# The restarted controller commanded again: its commands reach the monitor, whose command
# columns then change from row to row (they hold the last command while none comes; a row's
# telemetry flags alone would not do: a row without fresh telemetry shows flags 0).
cmd_cols = [f"v{i}_cmd_{c}" for i in (1, 2) for c in ("vx_m_s", "vy_m_s", "vz_m_s", "psi_dot_rad_s")]
def commands_changed(j): return any(rows[j][c] != rows[j - 1][c] for c in cmd_cols)
after_restart = [j for j in range(1, len(rows)) if rows[j]["t_s"] >= sim(t_kill) + 1.0 and commands_changed(j)]
print(f"samples with a new command after the restart: {len(after_restart)}")
assert len(after_restart) >= 30, "the restarted controller did not command"
# 1. Stale commands: hover. From 0.2 s after the stop (deadline 50 ms, plus the reaction) to
# the continue, each vehicle brakes to rest near where the hold engaged: within HOLD_M of it
# (braking from the ~0.6 m/s of the climb), and in the last 0.5 s of the hold within REST_M of
# itself (at rest: in flight it moves ~0.3 m in 0.5 s). After the commands returned, it flies
# on: more than REST_M in 2.5 s.
# The stop is found in the data, on the run's own time axis: while the controller is stopped
# it publishes no command, so the commands in the time series stay exactly the same. (The wall
# clock alone misplaces it when a loaded machine lets the helicopters' process fall behind
# real time.) It is the pause of 2 s or more nearest to where the wall clock puts the stop.
HOLD_M, REST_M = 0.6, 0.1
pauses, start = [], 0
for j in range(1, len(rows) + 1):
    if j == len(rows) or commands_changed(j):
        if rows[j - 1]["t_s"] - rows[start]["t_s"] >= 2.0:
            pauses.append((rows[start]["t_s"], rows[j - 1]["t_s"]))
        start = j
assert pauses, "no pause of the commands of 2 s or more in the time series"
t_pause, t_resume = min(pauses, key=lambda p: abs(p[0] - sim(t_stop1)))
print(f"commands paused from {t_pause:.3f} to {t_resume:.3f} s (the wall clock says {sim(t_stop1):.3f} to {sim(t_cont1):.3f} s)")
a, b = t_pause + 0.2, t_resume
# For the triage of a failure on a starved machine: with LAYOUT split the helicopters' and the
# cable's processes couple through the stiff hook spring in real time; when they fall behind,
# the hook forces jump far above the load's weight (~1-10 N here) before the hold has anything
# to do with it. (With LAYOUT physics the executor steps the three back to back.)
f_before = max(max(r["f1_n"], r["f2_n"]) for r in rows if a - 1.5 <= r["t_s"] <= a - 0.2)
print(f"largest hook force in the 1.3 s before the stop: {f_before:.1f} N")
for i in (1, 2):
    # (before: printed only, so any two samples do)
    before, held, rest_, after = moved(a - 1.5, a - 0.2, i, 1), moved(a, b, i), moved(b - 0.5, b, i), moved(b + 0.3, b + 2.8, i)
    print(f"vehicle {i}: moved {before:.3f} m in the 1.3 s before; while holding ({a:.2f}..{b:.2f} s) {held:.3f} m, "
          f"{rest_:.3f} m in its last 0.5 s; {after:.3f} m in 2.5 s after the commands returned")
    assert held < HOLD_M and rest_ < REST_M, f"vehicle {i} did not hold"
    assert after > REST_M, f"vehicle {i} did not resume after the commands returned"
assert re.search(r"heli1 tandem/velocity_command key 1: (\d+) stale", heli_out), "no stale commands counted"
stale_cmd = int(re.search(r"heli1 tandem/velocity_command key 1: (\d+) stale", heli_out).group(1))
print(f"heli1: {stale_cmd} iterations with stale commands")
assert stale_cmd > 1000, stale_cmd
print("summary exit:", s["exit"])
PY
