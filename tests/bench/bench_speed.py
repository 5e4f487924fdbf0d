#!/usr/bin/env python3
"""bench_speed.py: the speed of a lock-step run in every placement, against its floor and the
vendors' own latency, all measured in this one invocation. Not a test (CI does not run it):
speed is measured here, never asserted.

  tests/bench/bench_speed.py [--seconds 20] [--repeats 3] [--json FILE] [--no-build]
                             [--compare LABEL=BUILD_DIR] [--skip-dds] [--only NAME] [--skip NAME]

It builds tandem in Release (cmake -DCMAKE_BUILD_TYPE=Release on $TANDEM_BUILD_DIR, default
build/), then, --repeats times and interleaved (so a change of machine load hits every row):
  - every placement of scenarios/figure-eight.json for --seconds simulated seconds (lock-step,
    so every row computes the same numbers; the final digests are printed to show it), and
    variants of Fast DDS without same-host shared memory and intraprocess delivery
    (TANDEM_SHARED_MEMORY=off) and with Fast DDS's gettid system calls (TANDEM_GETTID_CACHE=off),
    per component on Cyclone with iceoryx (TANDEM_ICEORYX=on) and without shared memory,
    variants of per component on Cyclone: without write batching (TANDEM_WRITE_BATCH=off),
    with the earlier flow-control window and Progress batching (--set lockstep.*: 16, 8),
    recorded (--record: the main job's configuration, the recorder in the monitor's process),
    recorded with the recorder in a process of its own, and recorded with the recorder's
    writer inline (settings.write_queue_mib 0; a recorded run's digest includes the
    recorder's, so it differs from the unrecorded rows' and equals between the two);
  - the floor: tests/bench/bench_floor, the same physics steps with the cores called directly;
then once: the one-way latency of each vendor (Cyclone's own ddsperf ping-pong, and
tests/bench/bench_pingpong through the project's transport for both vendors, with a 240-byte
VehicleState, the lock-step frame), and the cores' Google Benchmarks.

The table gives, per row, the medians over the repeats and the spread (min-max) of the
real-time factor; the step-loop wall time per 1 ms step; its ratio to in-process; the
lock-step overhead per step (step-loop wall per step minus the floor's) divided by the vendor's
one-way latency; the number of processes; and the CPU time per step of the command and every
process it started (getrusage of the children, user + system), in all and per process. Below
the table: the samples all producers wrote per step (from a recorded row's counts files). --compare runs the placements and the floor also with another build (e.g.
the code before a change, built in its own directory), interleaved with this one.
The JSON (--json, default /tmp/tandem-bench-<time>.json) has every sample and the machine.
DDS runs use a test domain taken with the same lock files as the tests.
"""
import argparse
import json
import os
import platform
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from test_domain import acquire_domain  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
SCENARIO = REPO / "scenarios" / "figure-eight.json"
SAMPLE_BYTES = 240  # CDR size of msg::VehicleState (idl: u32 + FrameHeader + 26 doubles)

PLACEMENTS = [
    # name, verb, deployment, vendor[, variant]: a variant sets environment variables ("env"),
    # adds arguments ("args") or a recorder component with settings to the deployment ("recorder").
    ("in-process (local)", "run", "single-process.json", "local"),
    ("one process, Cyclone DDS", "run", "single-process.json", "cyclonedds"),
    ("one process, Fast DDS", "run", "single-process.json", "fastdds"),
    # Same-host paths off (shared memory and intraprocess delivery): everything through UDP on lo.
    ("one process, Fast DDS, no shared memory", "run", "single-process.json", "fastdds",
     {"env": {"TANDEM_SHARED_MEMORY": "off"}}),
    # Fast DDS's own gettid system calls (Debian's build keeps its asserts) left in place.
    ("one process, Fast DDS, no gettid cache", "run", "single-process.json", "fastdds",
     {"env": {"TANDEM_GETTID_CACHE": "off"}}),
    ("per component, Cyclone DDS", "launch", "per-component.json", "cyclonedds"),
    # Cyclone's iceoryx shared memory, which qos/vendor/cyclonedds.json keeps off by default
    # (TANDEM_ICEORYX=on: tandem launch runs iox-roudi), and everything on UDP for comparison.
    ("per component, Cyclone DDS, iceoryx", "launch", "per-component.json", "cyclonedds",
     {"env": {"TANDEM_ICEORYX": "on"}}),
    ("per component, Cyclone DDS, no shared memory", "launch", "per-component.json", "cyclonedds",
     {"env": {"TANDEM_SHARED_MEMORY": "off"}}),
    ("per component, Cyclone, no write batching", "launch", "per-component.json", "cyclonedds",
     {"env": {"TANDEM_WRITE_BATCH": "off"}}),
    # The flow-control window and Progress batching the scenarios had before (W 16, P 8).
    ("per component, Cyclone, window 16, Progress every 8", "launch", "per-component.json", "cyclonedds",
     {"args": ["--set", "lockstep.window_steps=16", "--set", "lockstep.progress_every_steps=8"]}),
    # The main job's configuration (deploy/run-main.sh): per component, recorded (the recorder in
    # the monitor's process, per-component.json's recorder_process), and the recorder in a
    # process of its own.
    ("per component, Cyclone, recorded", "launch", "per-component.json", "cyclonedds", {"args": ["--record"]}),
    ("per component, Cyclone, recorded, recorder's own process", "launch", "per-component.json", "cyclonedds",
     {"recorder": {}, "recorder_own_process": True}),
    ("per component, Cyclone, recorded, writer inline", "launch", "per-component.json", "cyclonedds",
     {"recorder": {"write_queue_mib": 0}}),
    ("per component, Fast DDS", "launch", "per-component.json", "fastdds"),
    ("per component, Fast DDS, no shared memory", "launch", "per-component.json", "fastdds",
     {"env": {"TANDEM_SHARED_MEMORY": "off"}}),
    ("per component, Fast DDS, no gettid cache", "launch", "per-component.json", "fastdds",
     {"env": {"TANDEM_GETTID_CACHE": "off"}}),
    ("helis+cable in one process, Cyclone", "launch", "physics-process.json", "cyclonedds"),
    ("mixed vendors (helicopters Fast)", "launch", "mixed-vendor.json", "cyclonedds"),
]
# The one-way latency that bounds each placement's hop (mixed: the slower vendor).
HOP_VENDOR = {"local": None, "cyclonedds": "cyclonedds", "fastdds": "fastdds"}
CYCLONE_LO = ('<CycloneDDS><Domain><General><Interfaces><NetworkInterface address="127.0.0.1" multicast="true"/>'
              '</Interfaces><AllowMulticast>spdp</AllowMulticast></General></Domain></CycloneDDS>')


def log(msg):
    print(msg, file=sys.stderr, flush=True)




def machine():
    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "unknown")

    def pkg(name):
        r = subprocess.run(["dpkg-query", "-W", "-f=${Version}", name], capture_output=True, text=True)
        return r.stdout.strip() or None

    return {
        "cpu_model": cpu,
        "cores": os.cpu_count(),
        "nproc": len(os.sched_getaffinity(0)),
        "kernel": platform.release(),
        "vendors": {"fastdds": pkg("libfastrtps2.9"), "fastcdr": pkg("libfastcdr1"),
                    "cyclonedds": pkg("libddsc0debian") or pkg("cyclonedds-dev"),
                    "cyclonedds_tools": pkg("cyclonedds-tools"), "google_benchmark": pkg("libbenchmark-dev"),
                    "xxhash": pkg("libxxhash-dev")},
    }


def loadavg():
    return [float(x) for x in open("/proc/loadavg").read().split()[:3]]


def build(build_dir, targets):
    env = dict(os.environ)
    subprocess.run(["cmake", "-S", str(REPO), "-B", str(build_dir), "-DCMAKE_BUILD_TYPE=Release"], check=True,
                   stdout=subprocess.DEVNULL, env=env)
    subprocess.run(["cmake", "--build", str(build_dir), "-j", str(os.cpu_count()), "--target", *targets], check=True,
                   stdout=subprocess.DEVNULL, env=env)


def deployment_with_recorder(deploy, settings, own_process, work):
    """The deployment plus a recorder component with `settings`, where --record would put it (the
    deployment's recorder_process), or in a process of its own when `own_process`."""
    d = json.load(open(REPO / "deploy" / deploy))
    d["components"].append({"name": "recorder", "kind": "recorder", "settings": settings})
    host = None if own_process else d.pop("recorder_process", None)
    if host:
        next(p for p in d["processes"] if p["name"] == host)["components"].append("recorder")
    else:
        d["processes"].append({"name": "recorder", "vendor": "default", "components": ["recorder"]})
    path = Path(tempfile.mkdtemp(dir=work)) / deploy
    path.write_text(json.dumps(d, indent=1))
    return path


def children_cpu_s():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def run_placement(tandem, verb, deploy, vendor, seconds, domain, work, variant=None):
    variant = variant or {}
    out = Path(tempfile.mkdtemp(dir=work))
    deploy_path = REPO / "deploy" / deploy
    if "recorder" in variant:
        deploy_path = deployment_with_recorder(deploy, variant["recorder"], variant.get("recorder_own_process", False), work)
    d = json.load(open(deploy_path))
    recorder_added = "--record" in variant.get("args", []) and verb == "launch" and "recorder_process" not in d
    processes = len(d["processes"]) + (1 if recorder_added else 0)
    cmd = [str(tandem), verb]
    cmd += ["--deploy", str(deploy_path)] if verb == "run" else [str(deploy_path)]
    cmd += ["--scenario", str(SCENARIO), "--dds", vendor, "--domain", str(domain), "--duration-s", str(seconds),
            "--runs-dir", str(out), "--name", "run", "--no-progress", "--no-digests"] + variant.get("args", [])
    env = dict(os.environ, **variant.get("env", {}))
    cpu0 = children_cpu_s()
    t0 = time.monotonic()
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=max(120, 60 * seconds), env=env)
    wall = time.monotonic() - t0
    cpu = children_cpu_s() - cpu0  # the command and every process it started and waited for
    if r.returncode != 0:
        lines = [l for l in (r.stdout + r.stderr).splitlines() if l.strip()]
        return {"ok": False, "error": lines[-1] if lines else f"exit {r.returncode}"}
    s = json.load(open(out / "run" / "summary.json"))
    rtf = float(s["real_time_factor"])
    steps = seconds * 1000
    result = {"ok": True, "rtf": rtf, "step_wall_s": seconds / rtf, "command_wall_s": wall,
              "final_digest": s["final_digest"], "processes": processes, "cpu_s": cpu,
              "cpu_us_per_step": 1e6 * cpu / steps, "cpu_us_per_step_per_process": 1e6 * cpu / steps / processes}
    # With a recorder, every process wrote its producers' counts: the samples written per step.
    counts = sorted((out / "run" / "counts").glob("written-*.json")) if (out / "run" / "counts").exists() else []
    if counts:
        written = sum(n for f in counts for keys in json.load(open(f)).values() for n in keys.values())
        result["samples_written_per_step"] = written / steps
    return result


def run_floor(floor, seconds):
    r = subprocess.run([str(floor), str(SCENARIO), str(seconds)], capture_output=True, text=True, check=True)
    d = json.loads(r.stdout.strip().splitlines()[-1])
    return {"ok": True, "rtf": d["rtf"], "step_wall_s": d["wall_s"], "command_wall_s": d["wall_s"]}


def ddsperf_one_way(domain, seconds=6):
    """Cyclone's ddsperf ping-pong (reliable, listener mode, KS topic of SAMPLE_BYTES):
    the median over the per-second reports of its p50/p90/p99, which are RTT/2 already."""
    env = dict(os.environ, CYCLONEDDS_URI=CYCLONE_LO)
    pong = subprocess.Popen(["ddsperf", "-i", str(domain), f"-D{seconds + 3}", "pong"], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        time.sleep(0.3)
        r = subprocess.run(["ddsperf", "-i", str(domain), f"-D{seconds}", "ping", "size", str(SAMPLE_BYTES)],
                           env=env, capture_output=True, text=True, timeout=seconds + 30)
    finally:
        pong.terminate()
        pong.wait()
    rows = []
    for line in r.stdout.splitlines():
        if f" size {SAMPLE_BYTES} " in line and " 50% " in line:
            f = line.split()
            rows.append({k: float(f[f.index(k) + 1].rstrip("us")) for k in ("50%", "90%", "99%")})
    rows = rows[1:] or rows  # the first second includes discovery
    if not rows:
        return {"ok": False, "error": "ddsperf printed no latency lines"}
    return {"ok": True, "tool": "ddsperf", "one_way_us_p50": statistics.median(x["50%"] for x in rows),
            "one_way_us_p90": statistics.median(x["90%"] for x in rows),
            "one_way_us_p99": statistics.median(x["99%"] for x in rows)}


def pingpong_one_way(tool, vendor, domain, count=5000):
    pong = subprocess.Popen([str(tool), "pong", "--dds", vendor, "--domain", str(domain)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        r = subprocess.run([str(tool), "ping", "--dds", vendor, "--domain", str(domain), "--count", str(count)],
                           capture_output=True, text=True, timeout=300)
    finally:
        try:
            pong.wait(timeout=10)
        except subprocess.TimeoutExpired:
            pong.kill()
            pong.wait()
    if r.returncode != 0:
        return {"ok": False, "error": (r.stderr.strip().splitlines() or ["?"])[-1]}
    d = json.loads(r.stdout.strip().splitlines()[-1])
    d.update(ok=True, tool="bench_pingpong")
    return d


def google_benchmarks(build_dir):
    out = {}
    for exe in ("tests/cable/bench_cable_step", "tests/helicopter/bench_helicopter_step",
                "tests/controller/bench_controller_tick"):
        path = build_dir / exe
        if not path.exists():
            out[path.name] = {"ok": False, "error": "not built"}
            continue
        with tempfile.NamedTemporaryFile(suffix=".json") as f:
            # --benchmark_out: one of them prints with its own console reporter.
            r = subprocess.run([str(path), f"--benchmark_out={f.name}", "--benchmark_out_format=json",
                                "--benchmark_min_time=0.3"], capture_output=True, text=True,
                               env=dict(os.environ, TANDEM_SOURCE_DIR=str(REPO)))
            if r.returncode != 0:
                out[path.name] = {"ok": False, "error": (r.stderr.strip().splitlines() or ["?"])[-1]}
                continue
            result = json.load(open(f.name))
        out[path.name] = {"ok": True, "benchmarks": [
            {"name": b["name"], "real_time": b["real_time"], "cpu_time": b["cpu_time"], "time_unit": b["time_unit"]}
            | {k: v for k, v in b.items() if k in ("x_realtime", "masses")} for b in result["benchmarks"]]}
    return out


def summarise(samples):
    ok = [s for s in samples if s["ok"]]
    if not ok:
        return {"ok": False, "runs": len(samples), "failures": len(samples),
                "error": samples[-1]["error"] if samples else "not run"}
    rtf = [s["rtf"] for s in ok]
    digests = sorted({s.get("final_digest") for s in ok if s.get("final_digest")})
    return {"ok": True, "runs": len(samples), "failures": len(samples) - len(ok), "rtf_median": statistics.median(rtf),
            "rtf_min": min(rtf), "rtf_max": max(rtf),
            # The step-loop wall time per 1 ms step at the median real-time factor.
            "step_us_median": 1e3 / statistics.median(rtf),
            "command_wall_s_median": statistics.median(s["command_wall_s"] for s in ok), "final_digests": digests,
            "cpu_us_per_step_median": statistics.median(s["cpu_us_per_step"] for s in ok) if "cpu_s" in ok[0] else None,
            "cpu_us_per_step_per_process_median": (statistics.median(s["cpu_us_per_step_per_process"] for s in ok)
                                                   if "cpu_s" in ok[0] else None),
            "processes": ok[0].get("processes"),
            "samples_written_per_step": ok[0].get("samples_written_per_step"),
            "errors": [s["error"] for s in samples if not s["ok"]]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seconds", type=float, default=20.0, help="simulated seconds per run (default 20; 240 = the whole figure-eight)")
    ap.add_argument("--repeats", type=int, default=3, help="runs per row, interleaved (default 3)")
    ap.add_argument("--json", type=Path, help="where the JSON goes (default /tmp/tandem-bench-<time>.json)")
    ap.add_argument("--no-build", action="store_true", help="use the build as it is")
    ap.add_argument("--compare", action="append", default=[], metavar="LABEL=BUILD_DIR",
                    help="also run the placements and floor with BUILD_DIR's executables (repeatable)")
    ap.add_argument("--only", action="append", default=[], help="run only placements whose name contains this")
    ap.add_argument("--skip", action="append", default=[], help="leave out placements whose name contains this")
    ap.add_argument("--skip-dds", action="store_true", help="no DDS placements or latency (local and floor only)")
    a = ap.parse_args()
    build_dir = Path(os.environ.get("TANDEM_BUILD_DIR", REPO / "build"))
    builds = [("this", build_dir)]
    for c in a.compare:
        label, _, d = c.partition("=")
        builds.append((label, Path(d).resolve()))
    if not a.no_build:
        log(f"bench_speed: building Release in {build_dir}")
        build(build_dir, ["tandem", "bench_floor", "bench_pingpong", "bench_cable_step", "bench_helicopter_step",
                          "bench_controller_tick"])
    for label, d in builds:
        if not (d / "components/app/tandem").exists():
            sys.exit(f"bench_speed: {label}: no {d / 'components/app/tandem'} (build it first)")
    domain, _lock = acquire_domain('bench_speed')
    placements = [p for p in PLACEMENTS if (not a.only or any(o in p[0] for o in a.only))
                  and not any(k in p[0] for k in a.skip) and not (a.skip_dds and p[3] != "local")]
    report = {"machine": machine(), "scenario": str(SCENARIO.relative_to(REPO)), "simulated_s": a.seconds,
              "repeats": a.repeats, "domain": domain, "load_start": loadavg(), "builds": {}, "started": time.time()}
    samples = {label: {"floor": []} | {p[0]: [] for p in placements} for label, _ in builds}
    with tempfile.TemporaryDirectory(prefix="tandem-bench.") as work:
        for rep in range(a.repeats):
            for label, d in builds:
                # The floor calls only the cores; a compared build without bench_floor uses this one's.
                floor = d / "tests/bench/bench_floor"
                floor = floor if floor.exists() else build_dir / "tests/bench/bench_floor"
                log(f"  repeat {rep + 1}/{a.repeats} [{label}] floor")
                samples[label]["floor"].append(run_floor(floor, a.seconds))
                for name, verb, deploy, vendor, *variant in placements:
                    log(f"  repeat {rep + 1}/{a.repeats} [{label}] {name}")
                    s = run_placement(d / "components/app/tandem", verb, deploy, vendor, a.seconds, domain, work,
                                      variant[0] if variant else None)
                    s["load"] = loadavg()
                    samples[label][name].append(s)
    latency = {}
    if not a.skip_dds:
        log("  latency: ddsperf (Cyclone), bench_pingpong (both vendors)")
        latency["cyclonedds_ddsperf"] = ddsperf_one_way(domain)
        for v in ("cyclonedds", "fastdds"):
            latency[f"{v}_transport"] = pingpong_one_way(build_dir / "tests/bench/bench_pingpong", v, domain)
    log("  Google Benchmarks")
    report["google_benchmarks"] = google_benchmarks(build_dir)
    report["latency"] = latency
    report["load_end"] = loadavg()
    for label, _ in builds:
        report["builds"][label] = {"build_dir": str(dict(builds)[label]),
                                   "rows": {k: summarise(v) | {"samples": v} for k, v in samples[label].items()}}
    out = a.json or Path(f"/tmp/tandem-bench-{time.strftime('%Y%m%dT%H%M%S')}.json")
    out.write_text(json.dumps(report, indent=2))
    print_table(report, placements)
    print(f"\nJSON: {out}")


def print_table(report, placements):
    m = report["machine"]
    print(f"machine: {m['cpu_model']}, {m['nproc']} cores, kernel {m['kernel']}; "
          f"Fast DDS {m['vendors']['fastdds']}, Cyclone DDS {m['vendors']['cyclonedds']}")
    print(f"load average: start {report['load_start']}, end {report['load_end']}")
    print(f"{report['scenario']}, {report['simulated_s']:g} s simulated per run, lock-step, "
          f"{report['repeats']} runs per row (median, min-max)\n")
    lat = report["latency"]
    hop = {v: lat.get(f"{v}_transport", {}).get("one_way_us_p50") for v in ("cyclonedds", "fastdds")}
    print(f"{'build':6} {'row':48} {'RTF med':>8} {'min-max':>13} {'us/step':>8} {'/local':>7} {'overhead us':>11} "
          f"{'/ hop':>6} {'procs':>5} {'CPU us/step':>11} {'/process':>8}  digest")
    for label, b in report["builds"].items():
        rows = b["rows"]
        floor = rows["floor"]
        local = rows.get(PLACEMENTS[0][0], {})
        for name in ["floor"] + [p[0] for p in placements]:
            r = rows[name]
            if not r["ok"]:
                print(f"{label:6} {name:48} FAILED {r['failures']}/{r['runs']}: {r['error']}")
                continue
            ratio = f"{r['rtf_median'] / local['rtf_median']:.3f}" if local.get("ok") else "-"
            over = r["step_us_median"] - floor["step_us_median"] if floor["ok"] and name != "floor" else None
            vendor = next((p[3] for p in placements if p[0] == name), None)
            h = hop.get("fastdds" if "mixed" in name else vendor) if vendor else None
            per_hop = f"{over / h:.1f}" if over is not None and h else "-"
            fails = f" ({r['failures']} failed)" if r["failures"] else ""
            cpu = r.get("cpu_us_per_step_median")
            cpu_p = r.get("cpu_us_per_step_per_process_median")
            print(f"{label:6} {name:48} {r['rtf_median']:8.2f} {r['rtf_min']:6.2f}-{r['rtf_max']:<6.2f} "
                  f"{r['step_us_median']:8.1f} {ratio:>7} {(f'{over:.1f}' if over is not None else '-'):>11} "
                  f"{per_hop:>6} {str(r.get('processes') or '-'):>5} {(f'{cpu:.0f}' if cpu else '-'):>11} "
                  f"{(f'{cpu_p:.0f}' if cpu_p else '-'):>8}  {','.join(r.get('final_digests', []))}{fails}")
        spw = [rows[p[0]].get("samples_written_per_step") for p in placements if rows[p[0]].get("ok")]
        spw = [x for x in spw if x]
        if spw:
            print(f"{label:6} samples written per step (every producer, from a recorded row's counts): {spw[0]:.2f}")
    if lat:
        print("\none-way latency, 240-byte sample (us, p50 / p90 / p99):")
        for k, v in lat.items():
            if v.get("ok"):
                print(f"  {k:24} {v['one_way_us_p50']:8.2f} {v['one_way_us_p90']:8.2f} {v['one_way_us_p99']:8.2f}")
            else:
                print(f"  {k:24} FAILED: {v.get('error')}")
    print("\ncores (Google Benchmark, real time):")
    for exe, g in report["google_benchmarks"].items():
        if not g["ok"]:
            print(f"  {exe}: FAILED: {g['error']}")
            continue
        for bm in g["benchmarks"]:
            print(f"  {bm['name']:44} {bm['real_time']:12.1f} {bm['time_unit']}")


if __name__ == "__main__":
    main()
