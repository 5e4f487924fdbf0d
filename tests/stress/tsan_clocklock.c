// Preloaded into the TSan runs (tests/stress/sanitize.sh thread). Debian's libfastrtps is built
// with libstdc++'s std::timed_mutex::try_lock_until(steady_clock), which calls glibc's
// pthread_mutex_clocklock; gcc 12's ThreadSanitizer runtime intercepts pthread_mutex_timedlock
// but not pthread_mutex_clocklock, so it never sees those locks taken and reports each unlock
// as "unlock of an unlocked mutex" (eprosima::fastrtps::rtps::RTPSParticipantImpl::sendSync,
// inlined in StatelessWriter::send_nts). This definition takes precedence over glibc's and
// turns a CLOCK_MONOTONIC deadline into a CLOCK_REALTIME one for pthread_mutex_timedlock,
// which TSan does intercept: the locks are then seen, and what they order is checked.
#define _GNU_SOURCE
#include <errno.h>
#include <pthread.h>
#include <time.h>

int pthread_mutex_clocklock(pthread_mutex_t* mutex, clockid_t clock, const struct timespec* deadline) {
  struct timespec abs = *deadline;
  if (clock != CLOCK_REALTIME) {
    struct timespec now_clock, now_real;
    if (clock_gettime(clock, &now_clock) != 0) return EINVAL;
    clock_gettime(CLOCK_REALTIME, &now_real);
    long long ns = (long long)(deadline->tv_sec - now_clock.tv_sec) * 1000000000LL +
                   (deadline->tv_nsec - now_clock.tv_nsec) + now_real.tv_nsec;
    abs.tv_sec = now_real.tv_sec + ns / 1000000000LL;
    abs.tv_nsec = ns % 1000000000LL;
    if (abs.tv_nsec < 0) {
      abs.tv_nsec += 1000000000LL;
      abs.tv_sec -= 1;
    }
  }
  return pthread_mutex_timedlock(mutex, &abs);
}
