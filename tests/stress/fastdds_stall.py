#!/usr/bin/env python3
"""fastdds_stall.py: runs a lock-step placement again and again under CPU load until it stalls,
and reports what the stalled streams' writers and readers hold, from the wire.

  tests/stress/fastdds_stall.py [--runs 50] [--seconds 20] [--load 2] [--deploy per-component.json]
                                [--dds fastdds] [--secure] [--stop-at-first] [--stacks] [--json FILE] [--tandem PATH]

Not a test (ctest does not run it): a tool to study the Fast DDS 2.9.1 reliable-stream stall
(../shared/specs/fastdds-stall-notes.md, docs/known-limitations.md).
Per run it starts --load busy loops (bounded: they end with the run), launches the placement
with per-step digests on, and watches the digest files. When no digest grows for 3 s while
the run is alive, the run counts as stalled: the RTPS traffic of the run's domain on loopback
(captured for the whole run with an AF_PACKET socket, root only) is summarised per writer ->
reader pair over the last 3 s: the writer's HEARTBEAT range (first..last = what its history
holds), the reader's last ACKNACK (base = everything below received; the set bits = what it
asks to be resent), the DATA / GAP / HEARTBEAT / ACKNACK counts, and the topic of each
endpoint (from SEDP). The run's own abort message (the executor names the missing frame and
its reader's status: matched writers, samples lost, rejected, buffered steps) is kept beside.
Without root, the capture is skipped and only the abort messages are reported.
--secure runs every launch with DDS Security (a PKI from `tandem security init` for the deployment,
made once); the wire capture then sees only encrypted submessages and is of little use.

Prints one line per run and a summary (runs, stalls, other failures); --json writes it all.
"""
import argparse
import json
import os
import socket
import struct
import subprocess
import sys
import tempfile
import threading
import time
from collections import defaultdict
from pathlib import Path

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from test_domain import acquire_domain  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
SILENT_S = 4.0

# RTPS submessage ids
INFO_DST, DATA, DATA_FRAG, HEARTBEAT, ACKNACK, GAP = 0x0E, 0x15, 0x16, 0x07, 0x06, 0x08
SEDP_PUB, SEDP_SUB = bytes.fromhex("000003c2"), bytes.fromhex("000004c2")
PID_SENTINEL, PID_TOPIC_NAME, PID_ENDPOINT_GUID = 0x0001, 0x0005, 0x005A
SPDP_WRITER, PID_PARTICIPANT_GUID, PID_ENTITY_NAME = bytes.fromhex("000100c2"), 0x0050, 0x0062


def sn(buf, off, e):
    hi, lo = struct.unpack_from(e + "iI", buf, off)
    return (hi << 32) | lo


def param_list(buf, off, end, e):
    """(pid, value bytes) of a parameter list, up to the sentinel."""
    while off + 4 <= end:
        pid, ln = struct.unpack_from(e + "HH", buf, off)
        if pid == PID_SENTINEL:
            return
        yield pid & 0x3FFF, buf[off + 4:off + 4 + ln]
        off += 4 + ln


class Capture:
    """Loopback RTPS traffic of one domain: SEDP topic names for the whole run, and a window of
    the latest submessages per (writer GUID, reader GUID)."""

    def __init__(self, domain):
        self.lo_port, self.hi_port = 7400 + 250 * domain, 7400 + 250 * domain + 250
        self.topics = {}  # endpoint GUID (16 bytes) -> topic name
        self.names = {}  # GUID prefix (12 bytes) -> participant name (tandem-<process>), from SPDP
        self.events = []  # (t, kind, writer_guid, reader_guid, fields)
        self.lock = threading.Lock()
        self.stop = False
        self.error = None
        try:
            self.sock = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.ntohs(0x0003))
            self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 32 << 20)
            self.sock.bind(("lo", 0))
            self.sock.settimeout(0.2)
        except (PermissionError, OSError) as ex:
            self.sock, self.error = None, f"no capture ({ex})"
            return
        self.thread = threading.Thread(target=self.loop, daemon=True)
        self.thread.start()

    def close(self):
        self.stop = True
        if self.sock:
            self.thread.join()
            self.sock.close()

    def loop(self):
        while not self.stop:
            try:
                pkt, addr = self.sock.recvfrom(65536)
            except socket.timeout:
                continue
            if addr[2] == socket.PACKET_OUTGOING:  # loopback shows every packet twice
                continue
            # Ethernet (14) + IPv4 + UDP
            if len(pkt) < 42 or pkt[12:14] != b"\x08\x00" or pkt[23] != 17:
                continue
            ihl = (pkt[14] & 0x0F) * 4
            udp = 14 + ihl
            dport = struct.unpack_from(">H", pkt, udp + 2)[0]
            if not (self.lo_port <= dport < self.hi_port):
                continue
            try:
                self.parse(pkt, udp + 8, time.monotonic())
            except (struct.error, IndexError):
                pass

    def parse(self, buf, off, t):
        if buf[off:off + 4] != b"RTPS":
            return
        src = buf[off + 8:off + 20]
        dst = b"\0" * 12
        off += 20
        while off + 4 <= len(buf):
            sid, flags = buf[off], buf[off + 1]
            e = "<" if flags & 1 else ">"
            ln = struct.unpack_from(e + "H", buf, off + 2)[0]
            b = off + 4
            end = len(buf) if ln == 0 else b + ln
            if sid == INFO_DST:
                dst = buf[b:b + 12]
            elif sid in (DATA, DATA_FRAG, HEARTBEAT, ACKNACK, GAP):
                rid, wid = buf[b + (4 if sid in (DATA, DATA_FRAG) else 0):][:4], buf[b + (8 if sid in (DATA, DATA_FRAG) else 4):][:4]
                if sid == ACKNACK:  # sent by the reader (src) to the writer (dst)
                    w, r = dst + wid, src + rid
                else:
                    w, r = src + wid, dst + rid
                if sid == DATA and wid in (SEDP_PUB, SEDP_SUB, SPDP_WRITER) and flags & 0x04:
                    self.sedp(buf, b, end, flags, e)
                elif sid in (DATA, DATA_FRAG):
                    self.add(t, "DATA", w, r, {"sn": sn(buf, b + 12, e)})
                elif sid == HEARTBEAT:
                    self.add(t, "HB", w, r, {"first": sn(buf, b + 8, e), "last": sn(buf, b + 16, e),
                                             "count": struct.unpack_from(e + "i", buf, b + 24)[0]})
                elif sid == ACKNACK:
                    base = sn(buf, b + 8, e)
                    nbits = struct.unpack_from(e + "I", buf, b + 16)[0]
                    words = [struct.unpack_from(e + "I", buf, b + 20 + 4 * i)[0] for i in range((nbits + 31) // 32)]
                    missing = [base + i for i in range(nbits) if words[i // 32] >> (31 - i % 32) & 1]
                    self.add(t, "ACKNACK", w, r, {"base": base, "missing": missing})
                elif sid == GAP:
                    self.add(t, "GAP", w, r, {"start": sn(buf, b + 8, e), "list_base": sn(buf, b + 16, e)})
            if ln == 0:
                break
            off = end

    def sedp(self, buf, b, end, flags, e):
        to_inline = struct.unpack_from(e + "H", buf, b + 2)[0]
        p = b + 4 + to_inline
        if flags & 0x02:  # inline QoS first
            for pid, v in param_list(buf, p, end, e):
                p += 4 + len(v)
            p += 4
        scheme = struct.unpack_from(">H", buf, p)[0]
        pe = "<" if scheme in (0x0003, 0x0001) else ">"
        guid = topic = pguid = name = None
        for pid, v in param_list(buf, p + 4, end, pe):
            if pid in (PID_TOPIC_NAME, PID_ENTITY_NAME):
                n = struct.unpack_from(pe + "I", v, 0)[0]
                text = v[4:4 + n].rstrip(b"\0").decode(errors="replace")
                if pid == PID_TOPIC_NAME:
                    topic = text
                else:
                    name = text
            elif pid == PID_ENDPOINT_GUID:
                guid = bytes(v[:16])
            elif pid == PID_PARTICIPANT_GUID:
                pguid = bytes(v[:16])
        with self.lock:
            if guid and topic:
                self.topics[guid] = topic
            if pguid and name:
                self.names[pguid[:12]] = name

    def add(self, t, kind, w, r, fields):
        with self.lock:
            self.events.append((t, kind, bytes(w), bytes(r), fields))
            if len(self.events) > 400_000:
                del self.events[:200_000]

    def summary(self, window_s, end=None):
        """Per writer -> reader pair with traffic in the window_s before end (default: now): the
        stream's state."""
        with self.lock:
            now = time.monotonic() if end is None else end
            ev = [x for x in self.events if now - window_s <= x[0] <= now]
            topics = dict(self.topics)
            names = dict(self.names)
        pairs = defaultdict(lambda: {"DATA": 0, "HB": 0, "ACKNACK": 0, "GAP": 0})
        for t, kind, w, r, f in ev:
            p = pairs[(w, r)]
            p[kind] += 1
            if kind == "HB":
                p["writer_history"] = [f["first"], f["last"]]
            elif kind == "ACKNACK":
                p["reader_acked_below"] = f["base"]
                p["reader_requests"] = f["missing"][:16]
            elif kind == "DATA":
                p["last_data_sn"] = f["sn"]
        out = []
        for (w, r), p in pairs.items():
            if w[12:16] in (SEDP_PUB, SEDP_SUB) or w[15] in (0xC2, 0xC7, 0xC3, 0xC4):  # builtin endpoints
                continue
            hist = p.get("writer_history")
            acked = p.get("reader_acked_below")
            # Behind: the writer holds samples the reader has not acknowledged.
            p["behind"] = bool(hist and acked is not None and acked <= hist[1])
            p.update(writer=w.hex(), reader=r.hex(), topic=topics.get(w, "?"),
                     writer_participant=names.get(w[:12], "?"), reader_participant=names.get(r[:12], "?"))
            out.append(p)
        out.sort(key=lambda p: (not p["behind"], p["topic"]))
        return out




class SchedSampler:
    """Every 0.25 s, per child process of the launcher (tandem run --process NAME): the CPU time it
    ran and the time its threads waited runnable on a run queue (/proc/PID/task/*/schedstat, ns).
    A member whose process waited most of a lease on the run queue was starved of CPU, not silent
    by itself."""

    def __init__(self, launcher_pid):
        self.launcher, self.samples, self.stop = launcher_pid, [], False  # (t, name, ran_ns, waited_ns)
        self.thread = threading.Thread(target=self.loop, daemon=True)
        self.thread.start()

    def children(self):
        out = {}
        for d in os.listdir("/proc"):
            if not d.isdigit():
                continue
            try:
                stat = open(f"/proc/{d}/stat").read()
                if int(stat[stat.rindex(")") + 2:].split()[1]) != self.launcher:
                    continue
                argv = open(f"/proc/{d}/cmdline").read().split("\0")
                out[int(d)] = argv[argv.index("--process") + 1] if "--process" in argv else d
            except (OSError, ValueError, IndexError):
                pass
        return out

    def loop(self):
        while not self.stop:
            t = time.monotonic()
            for pid, name in self.children().items():
                ran = waited = 0
                try:
                    for task in os.listdir(f"/proc/{pid}/task"):
                        a, b, _ = open(f"/proc/{pid}/task/{task}/schedstat").read().split()
                        ran, waited = ran + int(a), waited + int(b)
                except (OSError, ValueError):
                    continue
                self.samples.append((t, name, ran, waited))
            time.sleep(0.25)

    def close(self):
        self.stop = True
        self.thread.join()

    def window(self, start, end):
        """Per process: CPU ms it ran and ms its threads waited runnable in [start, end]."""
        first, last = {}, {}
        for t, name, ran, waited in self.samples:
            if start <= t <= end:
                first.setdefault(name, (t, ran, waited))
                last[name] = (t, ran, waited)
        return {n: {"ran_ms": round((last[n][1] - first[n][1]) / 1e6), "waited_ms": round((last[n][2] - first[n][2]) / 1e6),
                    "over_s": round(last[n][0] - first[n][0], 2)} for n in first if n in last}


def thread_stacks(pid):
    """Every thread's backtrace of a live process (gdb attaches and detaches; the process goes on)."""
    try:
        out = subprocess.run(["gdb", "-p", str(pid), "-batch", "-nx", "-ex", "set pagination off",
                              "-ex", "thread apply all bt"], capture_output=True, text=True, timeout=60).stdout
    except (OSError, subprocess.TimeoutExpired) as e:
        return f"gdb failed: {e}"
    return [l for l in out.splitlines() if l.startswith(("Thread ", "#"))]


def digest_sizes(run_dir):
    d = run_dir / "digests"
    return {p.name: p.stat().st_size for p in d.glob("*.u64")} if d.is_dir() else {}


def one_run(a, domain, work, i):
    run_dir = Path(work) / f"r{i}"
    cmd = [a.tandem, "launch", str(REPO / "deploy" / a.deploy), "--scenario", str(REPO / "scenarios/figure-eight.json"),
           "--dds", a.dds, "--domain", str(domain), "--duration-s", str(a.seconds), "--runs-dir", str(run_dir),
           "--name", "run", "--no-progress"]
    if a.pki:
        cmd += ["--secure", a.pki]
    cap = Capture(domain) if not a.no_capture else None
    # One process per busy loop, bounded by itself (it ends after 3 x the run's length + 60 s at the
    # latest) and killed by its pid when the run is over.
    busy = f"import time\nend = time.monotonic() + {3 * a.seconds + 60}\nwhile time.monotonic() < end: pass"
    loads = [subprocess.Popen([sys.executable, "-c", busy], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
             for _ in range(a.load)]
    t0 = time.monotonic()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    sched = SchedSampler(proc.pid)
    out_lines, lost_at = [], []

    def read_output():
        for line in proc.stdout:
            out_lines.append(line)
            if " lost: no progress" in line and not lost_at:
                lost_at.append(time.monotonic())

    reader = threading.Thread(target=read_output, daemon=True)
    reader.start()
    # The verdict is the executor's own watchdog ("stalled for", 10 s without a step); a
    # silence of the digest files (flushed every 1024 steps) only triggers a wire snapshot,
    # the latest of which is reported if the run then stalls.
    last, last_change, snap, snap_at = None, time.monotonic(), None, 0.0
    try:
        while proc.poll() is None:
            time.sleep(0.5)
            sizes = digest_sizes(run_dir / "run")
            now = time.monotonic()
            if sizes != last:
                last, last_change = sizes, now
            elif sizes and all(sizes.values()) and now - last_change > SILENT_S and now - snap_at > SILENT_S:
                snap_at = now
                snap = {"silent_since_s": round(last_change - t0, 1),
                        "digest_steps": {k: v // 8 for k, v in sizes.items()},
                        "wire": cap.summary(SILENT_S) if cap and cap.sock else None}
                if a.stacks:
                    snap["stacks"] = {name: thread_stacks(pid) for pid, name in sched.children().items()}
        proc.wait()
    finally:
        for p in loads:
            p.kill()
            p.wait()
        reader.join(timeout=5)
        sched.close()
        if cap:
            cap.close()
    text = "".join(out_lines)
    aborted = [l.strip() for l in text.splitlines() if "stalled for" in l or "aborted" in l]
    r = {"run": i, "exit": proc.returncode, "wall_s": round(time.monotonic() - t0, 1),
         "stalled": any("stalled for" in l for l in aborted),
         "message": aborted[0] if aborted else (text.strip().splitlines() or [""])[-1]}
    # Members that were silent for the lease while their process ran: the executor waited for
    # them (a starved machine); before, each of these runs aborted "member lost".
    late = [l.strip() for l in text.splitlines() if "silent for the lease but its process" in l]
    if late:
        r["late_members"] = late
    if r["stalled"] and snap:
        r["stall"] = snap
    if lost_at:
        # A lease abort: what every process got to run, and how long it waited for a CPU, in the
        # lease before it; and the Progress streams on the wire in that time.
        t = lost_at[0]
        r["lost"] = {"sched": sched.window(t - 2.5, t),
                     "progress_wire": [p for p in cap.summary(2.5, end=t) if p["topic"] == "tandem/progress"]
                     if cap and cap.sock else None}
    if cap and cap.error:
        r["capture"] = cap.error
    return r


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=50)
    ap.add_argument("--seconds", type=float, default=20)
    ap.add_argument("--load", type=int, default=2, help="busy loops beside each run (default 2)")
    ap.add_argument("--deploy", default="per-component.json")
    ap.add_argument("--dds", default="fastdds")
    ap.add_argument("--tandem", default=str(Path(os.environ.get("TANDEM_BUILD_DIR", REPO / "build")) / "components/app/tandem"))
    ap.add_argument("--stop-at-first", action="store_true", help="stop at the first stall")
    ap.add_argument("--no-capture", action="store_true")
    ap.add_argument("--stacks", action="store_true",
                    help="at a silence, every process's thread backtraces (needs gdb and ptrace rights)")
    ap.add_argument("--secure", action="store_true", help="secured runs (tandem security init for --deploy)")
    ap.add_argument("--json", type=Path)
    a = ap.parse_args()
    domain, _lock = acquire_domain('fastdds_stall')
    results = []
    with tempfile.TemporaryDirectory(prefix="tandem-stall.") as work:
        a.pki = None
        if a.secure:
            a.pki = str(Path(work) / "pki")
            subprocess.run([a.tandem, "security", "init", a.pki, "--deploy", str(REPO / "deploy" / a.deploy)],
                           check=True, stdout=subprocess.DEVNULL)
        for i in range(1, a.runs + 1):
            r = one_run(a, domain, work, i)
            r["load_avg"] = open("/proc/loadavg").read().split()[:3]
            results.append(r)
            state = "STALL" if r["stalled"] else ("ok" if r["exit"] == 0 else f"FAILED exit {r['exit']}")
            print(f"run {i:3}/{a.runs}: {state:14} {r['wall_s']:6.1f} s  load {' '.join(r['load_avg'])}"
                  + (f"  {len(r['late_members'])} late member(s) waited for" if r.get("late_members") else "")
                  + ("" if state == "ok" else f"  {r['message'][:300]}"), flush=True)
            if r.get("stall", {}).get("wire"):
                for p in [p for p in r["stall"]["wire"] if p["behind"]][:12]:
                    print(f"    {p['topic']:28} w {p['writer'][-8:]} -> r {p['reader'][-8:]}: writer holds "
                          f"{p.get('writer_history')}, reader acked below {p.get('reader_acked_below')}, asks "
                          f"{p.get('reader_requests')}; in {SILENT_S:g} s DATA {p['DATA']} HB {p['HB']} "
                          f"ACKNACK {p['ACKNACK']} GAP {p['GAP']}", flush=True)
            if "lost" in r:
                print("    CPU in the 2.5 s before the abort (ran / waited runnable, ms): " +
                      ", ".join(f"{n} {v['ran_ms']}/{v['waited_ms']}" for n, v in sorted(r["lost"]["sched"].items())),
                      flush=True)
                for p in r["lost"]["progress_wire"] or []:
                    if f"member {p['writer_participant'].removeprefix('tandem-')} (" in r["message"] or p["behind"]:
                        print(f"    progress {p['writer_participant']} -> {p['reader_participant']}: DATA {p['DATA']} "
                              f"(last sn {p.get('last_data_sn')}) HB {p['HB']} ACKNACK {p['ACKNACK']} GAP {p['GAP']}, "
                              f"writer holds {p.get('writer_history')}, reader acked below "
                              f"{p.get('reader_acked_below')}", flush=True)
            # Delete the per-run directory: 50 runs of digests add up.
            subprocess.run(["rm", "-rf", str(Path(work) / f"r{i}")])
            if r["stalled"] and a.stop_at_first:
                break
            if a.json:
                a.json.write_text(json.dumps({"args": vars(a) | {"json": str(a.json)}, "results": results}, indent=1))
    n, stalls = len(results), sum(r["stalled"] for r in results)
    other = sum(1 for r in results if not r["stalled"] and r["exit"] != 0)
    late = sum(1 for r in results if r.get("late_members"))
    print(f"\n{n} runs of {a.deploy} on {a.dds}, {a.seconds:g} s each, {a.load} busy loops: "
          f"{stalls} stalled, {other} failed otherwise, {n - stalls - other} ok; "
          f"{late} runs waited for a late member (silent for the lease, its process running)")
    if a.json:
        a.json.write_text(json.dumps({"args": vars(a) | {"json": str(a.json)}, "results": results}, indent=1))
    return 1 if stalls or other else 0


if __name__ == "__main__":
    sys.exit(main())
