#!/usr/bin/env bash
# garbage_writer.sh DDS WRITER DURATION_S: an outside participant writes garbage under tandem's
# type names (WRITER = tests/external/fastdds_garbage_writer: raw bytes through a type support of
# its own) on two topics a lock-step run reads, tandem/reference and tandem/obstacle_tracks (the
# scripted obstacles' instance), into a lock-step run of figure-eight.json on DDS in two
# processes. Checks: both processes end normally; every component's per-step digests equal
# those of the same run without the writer; the samples that do not decode are rejected and
# counted per sample:
#  - fastdds: by tandem's reader, in the run's output, "lock-step: input C T: N samples rejected"
#    for each of the two readers of each topic (controller, monitor), N = what the writer sent
#    undecodable, the samples under an unknown encapsulation id included;
#  - cyclonedds: by Cyclone itself, before any reader sees them: one warning "deserialization
#    T/TYPE failed" per sample, or per sample and matched reader (below); the
#    unknown-encapsulation sample is a "malformed packet" to Cyclone, dropped with its packet,
#    and blocks its writer's stream (robustness.md, "Garbage from a raw DDS writer").
# The writer's decodable samples (NaN in every double, run id 0) are ignored as another run's.
source "$(dirname "$0")/lib.sh"
dds="$1" writer="$2" duration="$3"
REPEAT=5
acquire_domain
# The run in two processes: "consumers" hosts the readers the garbage is for (controller and
# monitor read both topics), "physics" the rest. Lock-step waits for every member, so starting
# "physics" only once the writer's samples are acknowledged by the consumers' readers puts
# every garbage sample into them before the first step, however loaded the machine is.
python3 - "$SRC/deploy/single-process.json" "$WORK/two-process.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
d["name"] = "garbage-two-process"
consumers = ["controller", "mission", "obstacles", "wind", "monitor"]
# The process of the first component owns the run (publishes RunConfig): the consumers' one,
# which then makes its readers without waiting for the other process.
d["components"].sort(key=lambda c: c["name"] not in consumers)
d["processes"] = [{"name": "consumers", "vendor": "default", "components": consumers},
                  {"name": "physics", "vendor": "default", "components": ["heli1", "heli2", "cable"]}]
json.dump(d, open(sys.argv[2], "w"), indent=2)
PY
start() {  # start NAME PROCESS: one process of the run NAME, in the background
  bounded 120 "$TANDEM" run --scenario "$SRC/scenarios/figure-eight.json" --deploy "$WORK/two-process.json" \
    --process "$2" --dds "$dds" --domain "$DOMAIN" --run-id "$run_id" --duration-s "$duration" \
    --runs-dir "$WORK/runs" --name "$1" --no-progress >"$WORK/$1-$2.txt" 2>&1 &
  PIDS+=($!)
}
finish() {  # finish NAME: waits for both processes of the run NAME (the last two started)
  wait "${PIDS[-2]}" || { cat "$WORK/$1-consumers.txt"; fail "$1: the consumers' process failed"; }
  wait "${PIDS[-1]}" || { cat "$WORK/$1-physics.txt"; fail "$1: the physics process failed"; }
}
run_id=$((RANDOM * 32768 + RANDOM))
start clean consumers
start clean physics
finish clean
run_id=$((run_id + 1))
# The writer writes everything at once (KEEP_ALL, transient-local: each reader gets it when it
# matches), waits for the two readers of each topic and their acknowledgements, and stays.
"$writer" "$DOMAIN" 2 "$REPEAT" 120 >"$WORK/writer.txt" 2>&1 &
PIDS+=($!)
start garbage consumers
wait_for_line "$WORK/writer.txt" "^garbage-writer: encapsulation 12 34: " 90
start garbage physics
finish garbage
cat "$WORK/writer.txt"
grep -E "^(lock-step|done):" "$WORK/garbage-consumers.txt" || true
compare_digests "$WORK/runs/clean" "$WORK/runs/garbage"
python3 - "$WORK" "$dds" <<'PY' || { grep -v '^  ' "$WORK/garbage-consumers.txt" | cut -c1-300 | head -40; fail "check"; }
import re, sys
work, dds = sys.argv[1], sys.argv[2]
sent = {}
for line in open(f"{work}/writer.txt"):
    m = re.match(r"garbage-writer: (\S+): (\d+) undecodable, (\d+) decodable \(NaN\), matched (\d+); (\d+) with encapsulation", line)
    if m:
        sent[m[1]] = {"undecodable": int(m[2]), "matched": int(m[4]), "encapsulation": int(m[5])}
types = {"tandem/reference": "tandem::msg::Reference", "tandem/obstacle_tracks": "tandem::msg::ObstacleTrackSet"}
assert set(sent) == set(types), f"the writer did not report both topics: {sent}"
out = open(f"{work}/garbage-consumers.txt").read()
for topic, s in sent.items():
    assert s["matched"] == 2 and s["undecodable"] > 0, f"{topic}: {s}"
    if dds == "fastdds":
        want = s["undecodable"] + s["encapsulation"]
        for component in ("controller", "monitor"):
            m = re.search(rf"lock-step: input {component} {topic}: (\d+) samples rejected", out)
            got = int(m[1]) if m else 0
            print(f"{component} {topic}: {got} rejected (sent {want} undecodable)")
            assert got == want, f"{component} {topic}: {got} samples rejected, {want} sent"
    else:
        # Cyclone 0.10.2 deserialises a sample once for all readers of a process that are in
        # sync with the writer, and once per reader that is still catching up on the writer's
        # transient-local history: one warning per sample, or one per sample and reader.
        got = len(re.findall(rf"deserialization {topic}/{types[topic]} failed", out))
        least, most = s["undecodable"], s["undecodable"] * s["matched"]
        print(f"{topic}: Cyclone warned of {got} samples that did not deserialize (sent {s['undecodable']} to {s['matched']} readers)")
        assert least <= got <= most, f"{topic}: {got} deserialization warnings, {least} to {most} expected"
        malformed = len(re.findall(r"malformed packet received from vendor 1\.15", out))
        print(f"Cyclone dropped {malformed} packets as malformed (the unknown encapsulation id)")
        assert malformed >= 1, "no malformed-packet warning for the unknown encapsulation id"
    assert "rejected by the reader" not in out or dds == "fastdds", "Cyclone handed an undecodable sample to a reader"
PY
