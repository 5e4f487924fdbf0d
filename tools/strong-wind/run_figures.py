#!/usr/bin/env python3
"""Figures of docs/strong-wind.md from a run's timeseries.csv (the monitor's 60 Hz samples).

  recovery RUN_DIR...   the report's recovery measure after the figure-eight's gust (analysis.mjs:
                        from the wind's removal until the payload error |err| is back within
                        max(1.5 x calm RMS before the wind, 0.1 m) and stays there 5 s), the peak
                        in the 10 s after, and the tracking RMS after 20 s.
  tracking RUN_DIR...   commanded against achieved velocity per vehicle (RMS of the difference and
                        the largest |error| in x, y), the tracking RMS after 20 s, and the share of
                        samples with |err| > 2 m.
  swing RUN_DIR...      the payload's swing after the gust: the half-peaks of the swing angle alpha
                        (less its 4 s moving mean) from 123 s to 165 s, the envelope's decay rate
                        (a least-squares fit of log |alpha| over the half-peaks after the first),
                        the period, and gamma1 at 120, 130, 140 and 150 s (the load-share task's
                        height split, which eq. (4) assumes to be 0).
  samples RUN_DIR T0 T1 DT  one row per DT seconds from T0 to T1: the payload error (task 3's x, y),
                        alpha, and both vehicles' commanded and actual x-y velocities.
"""
import csv
import math
import sys


def load(run_dir):
    with open(f"{run_dir}/timeseries.csv") as f:
        rows = list(csv.DictReader(f))
    return [{k: float(v) for k, v in r.items()} for r in rows]


def err_norm(r):
    return math.sqrt(r["err_x_m"] ** 2 + r["err_y_m"] ** 2 + r["err_z_m"] ** 2)


def rms(xs):
    return math.sqrt(sum(x * x for x in xs) / len(xs)) if xs else float("nan")


def recovery(rows, t0=37.5, t1=120.0, settle=20.0):
    calm = rms([err_norm(r) for r in rows if settle <= r["t_s"] < t0])
    limit = max(1.5 * calm, 0.1)
    since = None
    rec = None
    for r in rows:
        if r["t_s"] < t1:
            continue
        if err_norm(r) <= limit:
            since = r["t_s"] if since is None else since
            if r["t_s"] - since >= 5:
                rec = since - t1
                break
        else:
            since = None
    peak = max(err_norm(r) for r in rows if t1 <= r["t_s"] < t1 + 10)
    return calm, limit, rec, peak


def swing(rows, t0=123.0, t1=165.0, mean_s=4.0):
    sel = [r for r in rows if t0 <= r["t_s"] <= t1]
    a = [r["alpha_rad"] for r in sel]
    t = [r["t_s"] for r in sel]
    half = int(round(mean_s * 60 / 2))
    hp = []
    for i in range(len(a)):
        w = a[max(0, i - half):i + half]
        hp.append(a[i] - sum(w) / len(w))
    peaks = [(t[i], abs(hp[i])) for i in range(1, len(a) - 1)
             if abs(hp[i]) >= abs(hp[i - 1]) and abs(hp[i]) > abs(hp[i + 1]) and abs(hp[i]) > math.radians(0.2)]
    fit = peaks[1:12]
    rate = period = float("nan")
    if len(fit) >= 3:
        xs, ys = [p[0] for p in fit], [math.log(p[1]) for p in fit]
        mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
        rate = -sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
        period = 2 * (fit[-1][0] - fit[0][0]) / (len(fit) - 1)
    g1 = {}
    for tt in (120.0, 130.0, 140.0, 150.0):
        r = min(rows, key=lambda r: abs(r["t_s"] - tt))
        g1[tt] = math.degrees(r["gamma1_rad"])
    return peaks, rate, period, g1


def samples(rows, t0, t1, dt):
    out, nxt = [], t0
    for r in rows:
        if r["t_s"] + 1e-9 >= nxt and r["t_s"] <= t1:
            nxt += dt
            out.append(f"| {r['t_s']:.1f} | {r['err_x_m']:.2f}, {r['err_y_m']:.2f} | {math.degrees(r['alpha_rad']):.1f} | "
                       f"{r['v1_cmd_vx_m_s']:.2f}, {r['v1_cmd_vy_m_s']:.2f} | {r['v1_vx_m_s']:.2f}, {r['v1_vy_m_s']:.2f} | "
                       f"{r['v2_cmd_vx_m_s']:.2f}, {r['v2_cmd_vy_m_s']:.2f} | {r['v2_vx_m_s']:.2f}, {r['v2_vy_m_s']:.2f} |")
    return out


def main():
    what, dirs = sys.argv[1], sys.argv[2:]
    if what == "samples":
        rows = load(dirs[0])
        print("| t [s] | err x, y [m] | alpha [deg] | v1 cmd x, y [m/s] | v1 x, y [m/s] | v2 cmd x, y [m/s] | v2 x, y [m/s] |")
        print("|---:|---|---:|---|---|---|---|")
        print("\n".join(samples(rows, float(dirs[1]), float(dirs[2]), float(dirs[3]))))
        return
    for d in dirs:
        rows = load(d)
        after = [r for r in rows if r["t_s"] >= 20.0]
        track = rms([err_norm(r) for r in after])
        if what == "recovery":
            calm, limit, rec, peak = recovery(rows)
            print(f"{d}: recovery {'none' if rec is None else f'{rec:.1f} s'} (limit {limit:.3f} m, calm RMS {calm:.3f} m), "
                  f"peak {peak:.2f} m, tracking RMS after 20 s {track:.3f} m")
        elif what == "tracking":
            out = [f"{d}: tracking RMS after 20 s {track:.3f} m, |err| > 2 m in {100 * sum(err_norm(r) > 2 for r in after) / len(after):.1f} %"]
            for v in (1, 2):
                for ax in ("vx", "vy", "vz"):
                    e = [r[f"v{v}_cmd_{ax}_m_s"] - r[f"v{v}_{ax}_m_s"] for r in after]
                    out.append(f"  v{v} {ax}: cmd-actual RMS {rms(e):.3f}, max |.| {max(abs(x) for x in e):.2f} m/s, "
                               f"cmd RMS {rms([r[f'v{v}_cmd_{ax}_m_s'] for r in after]):.2f} m/s")
            print("\n".join(out))
        elif what == "swing":
            peaks, rate, period, g1 = swing(rows)
            print(f"{d}: swing envelope decay {rate:.3f} 1/s, period {period:.2f} s; |alpha| half-peaks [deg] " +
                  " ".join(f"{t:.1f}:{math.degrees(v):.2f}" for t, v in peaks[:14]) +
                  "; gamma1 [deg] " + " ".join(f"{t:.0f} s {v:.1f}" for t, v in g1.items()))
        else:
            sys.exit(f"unknown figure {what}")


if __name__ == "__main__":
    main()
