#pragma once
// Whether another process of a lock-step run still exists, asked of the operating system
// (Linux /proc). The executor needs it because silence alone cannot tell a dead member from a
// starved one: on a 2-core machine under load a live member's Progress can arrive seconds
// late, and Fast DDS 2.9.1 did not report a SIGKILLed writer's lost liveliness within 10 s.
// Only members on the same machine and in the same pid namespace can be probed; every Progress
// sample says where its member runs (host_tag, pid), so each side can tell.
#include <cstdint>

namespace tandem::runtime {

/// Identifies this boot of this machine and this pid namespace: two processes with equal tags
/// see each other's pids. 0 if it cannot be determined (then nobody probes). Reads /proc: ask
/// once and keep it.
uint64_t this_host_tag();

enum class ProcessState {
  Running,  // exists and may run (running, sleeping, in disk wait)
  Stopped,  // exists but stopped by a signal or a tracer: it makes no progress until continued
  Gone,     // no such process, or a zombie: it has ended
};

/// The state of process `pid` on this host (pid > 0).
ProcessState probe_process(int32_t pid);

const char* to_string(ProcessState s);

}  // namespace tandem::runtime
