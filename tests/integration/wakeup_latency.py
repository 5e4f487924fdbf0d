#!/usr/bin/env python3
"""wakeup_latency.py SECONDS [LABEL]: how late a 1 ms sleep loop wakes up on this machine.

An async run steps at 1 kHz by the wall clock; a process that wakes late falls behind real
time. Prints the median, p99 and largest interval between wake-ups, and how many exceeded
20 ms and 100 ms, for the triage of a real-time test's failure on a loaded machine. Bounded:
it ends after SECONDS.
"""
import sys
import time

seconds = float(sys.argv[1])
label = sys.argv[2] if len(sys.argv) > 2 else "wake-up"
end = time.monotonic() + seconds
gaps = []
t = time.monotonic()
while t < end:
    time.sleep(0.001)
    now = time.monotonic()
    gaps.append(now - t)
    t = now
gaps.sort()
ms = lambda x: x * 1e3
print(f"{label}: 1 ms sleeps for {seconds:g} s: median {ms(gaps[len(gaps) // 2]):.2f} ms, "
      f"p99 {ms(gaps[int(len(gaps) * 0.99)]):.2f} ms, max {ms(gaps[-1]):.1f} ms; "
      f"{sum(g > 0.02 for g in gaps)} over 20 ms, {sum(g > 0.1 for g in gaps)} over 100 ms")
