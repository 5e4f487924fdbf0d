// The wall clock, in the one unit the project uses for it: integer nanoseconds of CLOCK_REALTIME
// since the Unix epoch, the time base of DDS source timestamps. Only executors (async pacing and
// stamps), transports and the host read it; cores and component shells never do.
#pragma once
#include <time.h>

#include <cstdint>

namespace tandem::transport {

/// [ns, Unix epoch] CLOCK_REALTIME now.
inline int64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace tandem::transport
