"""usage: compare_timeseries.py TIMESERIES_CSV NAME=FILE...

Each FILE holds samples seen on the ROS 2 topics: lines "topic step x y z" (p_world_m), or the
Cyclone peer's JSON lines. For every row of the run's timeseries.csv (t_s = step / 1000), the
sample of the same step on rt/tandem/vehicle_1/state, vehicle_2/state and payload_state must
equal v1_*, v2_*, payload_* to the CSV's 10 significant digits. Each file's first row of each
topic must lie within the first 40 % of the run: the ROS 2 QoS is volatile and the bridge makes a
ROS 2 topic's writer at its first sample, so what is written before the peer has discovered that
writer is lost, as for any late ROS 2 subscriber. After it, at most MAX_MISSING_FRACTION of the
rows may be missing: ROS 2's default QoS keeps the last 10 samples in the writer, so a reader
that falls more than 10 samples behind a 1 kHz stream (a loaded machine, a lock-step run faster
than real time, a Cyclone run's write batching that sends up to a flow-control window of steps
at once) loses samples by design. Seen for the Fast DDS peer of a Cyclone run: 8 of 180 rows at
a load of about 5, 30 of 180 at a load of about 4 with write batching; the Cyclone peer and the
recording lost at most 1. Every row that arrived must be equal.
"""
import csv
import json
import math
import sys

MAX_MISSING_FRACTION = 0.5
COLS = {"rt/tandem/vehicle_1/state": "v1", "rt/tandem/vehicle_2/state": "v2", "rt/tandem/payload_state": "payload"}


def load(path):
    got = {}
    for line in open(path, encoding="utf-8"):
        line = line.strip()
        if not line:
            continue
        if line.startswith("{"):
            s = json.loads(line)
            topic, step, p = s["topic"], int(s["msg"]["header"]["step"]), s["msg"]["p_world_m"]
        else:
            f = line.split()
            topic, step, p = f[0], int(f[1]), [float(x) for x in f[2:5]]
        got[(topic, step)] = p
    return got


def main():
    rows = list(csv.DictReader(open(sys.argv[1], encoding="utf-8")))
    bad = False
    for arg in sys.argv[2:]:
        name, path = arg.split("=", 1)
        got = load(path)
        for topic, col in COLS.items():
            matched, first, missing = 0, None, []
            for i, r in enumerate(rows):
                step = round(float(r["t_s"]) * 1000)
                p = got.get((topic, step))
                if p is None:
                    if first is not None:
                        missing.append(step)
                    continue
                if first is None:
                    first = i
                want = [float(r[f"{col}_{a}_m"]) for a in "xyz"]
                if not all(math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-9) for a, b in zip(p, want)):
                    print(f"FAIL {name}: {topic} step {step}: {p} vs timeseries {want}")
                    bad = True
                matched += 1
            print(f"{name}: {topic}: {matched} of {len(rows)} timeseries rows, equal, every row from "
                  f"t = {float(rows[first]['t_s']) if first is not None else None} s on" if not missing else
                  f"{name}: {topic}: {matched} of {len(rows)} rows, equal; {len(missing)} missing after the first "
                  f"(the writer's depth of 10): steps {missing[:10]}...")
            if first is None or first > 0.4 * len(rows) or len(missing) > MAX_MISSING_FRACTION * (len(rows) - first):
                print(f"FAIL {name}: {topic}: first row {first}, {len(missing)} missing after it")
                bad = True
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
