// A forked child that sleeps until killed: a process whose state a test controls (SIGSTOP,
// SIGKILL) for runtime::probe_process and the lock-step executor's silent-member rule.
#pragma once
#include <sys/types.h>
#include <unistd.h>

namespace tandem::test {

inline pid_t sleeping_child() {
  const pid_t pid = fork();
  if (pid == 0) {
    for (;;) pause();
  }
  return pid;
}

}  // namespace tandem::test
