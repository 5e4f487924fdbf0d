#!/usr/bin/env python3
"""The strong-wind runs and signals of docs/strong-wind.md, "Task 4 across a strong wind".

  run NAME WIND_KM_H PAYLOAD_KG [dotted.path=JSON ...] [--runs-dir DIR]
        the figure-eight with its wind windows emptied and a constant wind along +x (what
        scenarios/wind-sweep.json does), the payload mass set, and any scenario value
        overridden (e.g. controller.task4_wind.deflection_on_rad=0.0, wind.windows=[...], or
        vehicles.0.initial_position_m=[6,3,0.25]: a number indexes a list);
        written to DIR/scenarios/NAME.json (the repository's files untouched) and run in one
        process on the local transport; prints the tracking RMS after 20 s and when the
        across-wind latch (controller flag wind_across) first held.
  deflection RUN_DIR...
        the payload's lean from below the vehicles' midpoint, atan2(|r_xy|, -r_z) of
        r = payload - midpoint: min, mean and max over 0-20 s, 20-240 s and 40-120 s.
  force RUN_DIR...
        the horizontal hook-force sum the across-wind latch measures, |R_xy| of
        R = f1 c1 + f2 c2 (c_i the unit vector from the payload to vehicle i), through the
        controller's 5 s first-order mean (from the timeseries' samples): max over 0-20 s and
        40-240 s, mean over 40-240 s, and when it first passes 10, 15, 20 and 25 N.
  signals RUN_DIR T0 T1 DT
        one row per DT seconds: heights, the payload's and vehicles' x, gamma1, gamma2 and its
        error, the latch, vertical and x velocity against the command (vehicle 1), hook forces.
"""
import copy
import csv
import json
import math
import os
import subprocess
import sys

REPO = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from gust_experiments import absolute_files  # noqa: E402

WIND_ACROSS_BIT = 13  # ControllerFlag kFlagWindAcross


def load(run_dir):
    with open(f"{run_dir}/timeseries.csv") as f:
        return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]


def across(r):
    return (int(r["ctrl_flags"]) >> WIND_ACROSS_BIT) & 1


def run(args):
    runs_dir = "/tmp/strong-wind"
    if "--runs-dir" in args:
        i = args.index("--runs-dir")
        runs_dir = args[i + 1]
        args = args[:i] + args[i + 2:]
    name, wind_km_h, mass = args[0], float(args[1]), float(args[2])
    s = json.load(open(os.path.join(REPO, "scenarios/figure-eight.json")))
    absolute_files(s, os.path.join(REPO, "scenarios"))
    s["wind"]["windows"] = []
    s["wind"]["constant_v_world_m_s"] = [wind_km_h * 1000.0 / 3600.0, 0.0, 0.0]
    s["payload"]["mass_kg"] = mass
    for kv in args[3:]:
        key, value = kv.split("=", 1)
        o = s
        parts = key.split(".")
        for p in parts[:-1]:
            o = o[int(p)] if isinstance(o, list) else o.setdefault(p, {})
        o[int(parts[-1]) if isinstance(o, list) else parts[-1]] = json.loads(value)
    os.makedirs(os.path.join(runs_dir, "scenarios"), exist_ok=True)
    path = os.path.join(runs_dir, "scenarios", name + ".json")
    json.dump(s, open(path, "w"), indent=1)
    subprocess.run([os.path.join(REPO, "build/components/app/tandem"), "run", "--scenario", path, "--dds", "local",
                    "--runs-dir", runs_dir, "--name", name, "--no-progress", "--no-digests"],
                   check=True, stdout=subprocess.DEVNULL)
    sm = json.load(open(os.path.join(runs_dir, name, "summary.json")))
    t = sm["payload_tracking_rms_m"]["after_20_s"]
    rows = load(os.path.join(runs_dir, name))
    first = next((r["t_s"] for r in rows if across(r)), None)
    print(f"{name}: tracking RMS after 20 s {math.sqrt(t['x'] ** 2 + t['y'] ** 2 + t['z'] ** 2):.3f} m, "
          f"across-wind latch first at {'-' if first is None else f'{first:.1f} s'}")


def deflection(dirs):
    for d in dirs:
        lean = []
        for r in load(d):
            m = [0.5 * (r[f"v1_{a}_m"] + r[f"v2_{a}_m"]) for a in "xyz"]
            rx, ry, rz = (r[f"payload_{a}_m"] - m[i] for i, a in enumerate("xyz"))
            lean.append((r["t_s"], math.degrees(math.atan2(math.hypot(rx, ry), -rz))))
        out = []
        for a, b in ((0, 20), (20, 240), (40, 120)):
            v = [x for t, x in lean if a <= t < b]
            out.append(f"{a}-{b} s: {min(v):.1f} / {sum(v) / len(v):.1f} / {max(v):.1f}" if v else f"{a}-{b} s: -")
        print(f"{d}: lean [deg] min / mean / max  " + ", ".join(out))


def force(dirs, tau_s=5.0):
    for d in dirs:
        mean, last_t, series = None, None, []
        for r in load(d):
            rs = [0.0, 0.0, 0.0]
            for i, f in ((1, r["f1_n"]), (2, r["f2_n"])):
                c = [r[f"v{i}_{a}_m"] - r[f"payload_{a}_m"] for a in "xyz"]
                n = math.sqrt(sum(x * x for x in c))
                if n > 1e-9:
                    rs = [rs[k] + f * c[k] / n for k in range(3)]
            if mean is None:
                mean = rs
            else:
                k = min(1.0, (r["t_s"] - last_t) / tau_s)
                mean = [mean[j] + k * (rs[j] - mean[j]) for j in range(3)]
            last_t = r["t_s"]
            series.append((r["t_s"], math.hypot(mean[0], mean[1])))
        early = [x for t, x in series if t < 20]
        late = [x for t, x in series if 40 <= t < 240]
        first = []
        for level in (10, 15, 20, 25):
            t = next((t for t, x in series if x > level), None)
            first.append(f"{level} N {'-' if t is None else f'{t:.1f} s'}")
        print(f"{d}: mean |R_xy| [N] max 0-20 s {max(early):.1f}, 40-240 s max {max(late):.1f} mean "
              f"{sum(late) / len(late):.1f}; first above " + ", ".join(first))


def signals(d, t0, t1, dt):
    print("| t [s] | z1, z2 [m] | payload x [m] (vehicles' x) | gamma1 [deg] | gamma2 [deg] (error) | latched "
          "| vz1 (cmd) [m/s] | vx1 (cmd) [m/s] | f1, f2 [N] |")
    nxt = t0
    for r in load(d):
        t = r["t_s"]
        if t + 1e-9 < nxt or t > t1:
            continue
        nxt += dt
        print(f"| {t:.0f} | {r['v1_z_m']:.1f}, {r['v2_z_m']:.1f} | {r['payload_x_m']:.1f} ({r['v1_x_m']:.1f}, "
              f"{r['v2_x_m']:.1f}) | {math.degrees(r['gamma1_rad']):.0f} | {math.degrees(r['gamma2_rad']):.0f} "
              f"({math.degrees(r['e_gamma2_rad']):.0f}) | {'yes' if across(r) else 'no'} | {r['v1_vz_m_s']:.2f} "
              f"({r['v1_cmd_vz_m_s']:.2f}) | {r['v1_vx_m_s']:.2f} ({r['v1_cmd_vx_m_s']:.2f}) | {r['f1_n']:.1f}, "
              f"{r['f2_n']:.1f} |")


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    verb, rest = sys.argv[1], sys.argv[2:]
    if verb == "run":
        run(rest)
    elif verb == "deflection":
        deflection(rest)
    elif verb == "force":
        force(rest)
    elif verb == "signals":
        signals(rest[0], float(rest[1]), float(rest[2]), float(rest[3]))
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main()
