"""Checks that idl/codegen/gen_fastdds.py rejects bad Fast DDS knob files (qos/vendor/fastdds.json)
with an error naming the file and the key, and accepts the real one.

Usage: fastdds_knobs_test.py GEN_FASTDDS_PY REAL_KNOBS_JSON
"""
import json
import os
import subprocess
import sys
import tempfile


def run(gen: str, path: str):
    p = subprocess.run([sys.executable, gen, "check-knobs", path], capture_output=True, text=True)
    return p.returncode, p.stdout + p.stderr


def main() -> int:
    gen, real = sys.argv[1], sys.argv[2]
    failures = []
    rc, out = run(gen, real)
    if rc != 0:
        failures.append(f"the real knobs file was rejected: {out}")
    base = json.load(open(real, encoding="utf-8"))

    def variant(label, change, needle):
        data = json.loads(json.dumps(base))
        change(data)
        with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
            if isinstance(data, str):
                f.write(data)
            else:
                json.dump(data, f)
            name = f.name
        try:
            rc, out = run(gen, name)
            if rc == 0:
                failures.append(f"{label}: accepted")
            elif name not in out or needle not in out:
                failures.append(f"{label}: error does not name the file and '{needle}': {out.strip()}")
        finally:
            os.unlink(name)

    variant("unknown key", lambda d: d.update({"hearbeat_period_ns": 5}), "hearbeat_period_ns")
    variant("missing key", lambda d: d.pop("publish_mode"), "publish_mode")
    variant("bad enum", lambda d: d.update({"publish_mode": "sync"}), "publish_mode")
    variant("wrong type", lambda d: d.update({"initial_peer_participant_ids": "32"}), "initial_peer_participant_ids")
    variant("bool as int", lambda d: d.update({"udp_send_buffer_bytes": True}), "udp_send_buffer_bytes")
    variant("out of range", lambda d: d.update({"reliable_writer_heartbeat_period_ns": 10}),
            "reliable_writer_heartbeat_period_ns")
    variant("announcement above lease",
            lambda d: d.update({"participant_announcement_period_ns": d["participant_lease_ns"]}),
            "participant_announcement_period_ns")

    # Broken JSON: the error names the file and the line.
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
        f.write('{\n  "publish_mode": "synchronous",\n  oops\n}\n')
        name = f.name
    try:
        rc, out = run(gen, name)
        if rc == 0 or f"{name}:3" not in out:
            failures.append(f"broken JSON: {out.strip()}")
    finally:
        os.unlink(name)

    for f in failures:
        print("FAIL", f)
    print("ok" if not failures else f"{len(failures)} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
