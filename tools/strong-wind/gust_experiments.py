#!/usr/bin/env python3
"""The gust-recovery experiments of docs/strong-wind.md: the figure-eight (its 37.5-120 s gust of
5.5 m/s) with one change at a time, each run in one process with the local transport, then the
report's recovery measure (run_figures.py recovery) per run.

  python3 tools/strong-wind/gust_experiments.py [--tandem build/components/app/tandem]
                                                [--runs-dir /tmp/strong-wind] [--only NAME,...]

Variants (scenario files written to RUNS_DIR/scenarios/, the repository's files untouched):
  shipped        the scenario as shipped (task 3's swing damping k_swing_1_s = 0.3 1/s)
  no-swing-damping  controller: k_swing_1_s = 0 (the paper's task 3, eq. 16)
  no-authority   adaptation: authority_bound off (Section 8.3's clamps as printed)
  kvi0           adaptation: no horizontal velocity integral (nothing can wind up)
  dob-slow       adaptation: disturbance observer filter 3 s instead of 0.3 s (10x the memory)
  dob-off        adaptation: no disturbance observer
  task3-x2       controller: task 3 gains k_x1 = k_y1 = 1.5 (twice the paper's 0.75)
  task3-half     controller: k_x1 = k_y1 = 0.375 (half the paper's), no swing damping
  swing-ff       controller: the A_l swing feed-forward of eq. (5) on (the scenario has it off)
  kinematic      ideal vehicles (deploy/kinematic-single-process.json): perfect velocity tracking
  kinematic-no-swing-damping  the same, k_swing_1_s = 0
  kinematic-kg1-x5  the same, k_swing_1_s = 0 and k_gamma1_1 = 0.05 (five times the paper's: the
                 load-share task's height split unwinds five times faster)
"""
import argparse
import copy
import json
import os
import subprocess
import sys

REPO = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import run_figures  # noqa: E402


def absolute_files(o, base):
    if isinstance(o, dict):
        for k, v in o.items():
            if k == "file" and isinstance(v, str):
                o[k] = os.path.normpath(os.path.join(base, v))
            else:
                absolute_files(v, base)
    elif isinstance(o, list):
        for v in o:
            absolute_files(v, base)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--tandem", default=os.path.join(REPO, "build/components/app/tandem"))
    ap.add_argument("--runs-dir", default="/tmp/strong-wind")
    ap.add_argument("--only", default="")
    a = ap.parse_args()
    scen_dir = os.path.join(a.runs_dir, "scenarios")
    os.makedirs(scen_dir, exist_ok=True)
    base = json.load(open(os.path.join(REPO, "scenarios/figure-eight.json")))
    absolute_files(base, os.path.join(REPO, "scenarios"))
    gains = json.load(open(os.path.join(REPO, "components/helicopter/core/params/adaptation_gains.json")))

    def with_gains(edit):
        def f(s):
            g = copy.deepcopy(gains)
            edit(g)
            s["helicopter"]["adaptation_gains"] = g
        return f

    variants = {
        "shipped": (lambda s: None, None),
        "no-authority": (with_gains(lambda g: g["velocity"].update(authority_bound=False)), None),
        "kvi0": (with_gains(lambda g: g["velocity"].update(Kvi_1_s2=0.0)), None),
        "dob-slow": (with_gains(lambda g: g["disturbance_observer"].update(filter_time_constant_s=3.0)), None),
        "dob-off": (with_gains(lambda g: g["disturbance_observer"].update(enabled=False)), None),
        "no-swing-damping": (lambda s: s["controller"]["task3_xy"].update(k_swing_1_s=0.0), None),
        "task3-x2": (lambda s: s["controller"]["task3_xy"].update(k_x1=1.5, k_y1=1.5), None),
        "task3-half": (lambda s: s["controller"]["task3_xy"].update(k_x1=0.375, k_y1=0.375, k_swing_1_s=0.0), None),
        "swing-ff": (lambda s: s["controller"]["combination"].update(swing_feedforward=True), None),
        "kinematic": (lambda s: None, os.path.join(REPO, "deploy/kinematic-single-process.json")),
        "kinematic-no-swing-damping": (lambda s: s["controller"]["task3_xy"].update(k_swing_1_s=0.0),
                                       os.path.join(REPO, "deploy/kinematic-single-process.json")),
        "kinematic-kg1-x5": (lambda s: (s["controller"]["task3_xy"].update(k_swing_1_s=0.0),
                                        s["controller"]["task2_load_share"].update(k_gamma1_1=0.05)),
                             os.path.join(REPO, "deploy/kinematic-single-process.json")),
    }
    only = [x for x in a.only.split(",") if x]
    for name, (edit, deploy) in variants.items():
        if only and name not in only:
            continue
        s = copy.deepcopy(base)
        edit(s)
        path = os.path.join(scen_dir, name + ".json")
        json.dump(s, open(path, "w"), indent=1)
        cmd = [a.tandem, "run", "--scenario", path, "--dds", "local", "--runs-dir", a.runs_dir, "--name", name,
               "--no-progress", "--no-digests"]
        if deploy:
            cmd += ["--deploy", deploy]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        rows = run_figures.load(os.path.join(a.runs_dir, name))
        calm, limit, rec, peak = run_figures.recovery(rows)
        track = run_figures.rms([run_figures.err_norm(r) for r in rows if r["t_s"] >= 20.0])
        _, decay, _, _ = run_figures.swing(rows)
        print(f"| {name} | {'not recovered' if rec is None else f'{rec:.1f} s'} | {limit:.3f} | {calm:.3f} | "
              f"{peak:.2f} | {decay:.3f} | {track:.3f} |", flush=True)


if __name__ == "__main__":
    main()
