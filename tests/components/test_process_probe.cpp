// runtime::probe_process and this_host_tag: what the lock-step executor asks of the operating
// system before it takes a silent member on this machine for dead.
#include <gtest/gtest.h>
#include <signal.h>
#include <sched.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "sleeping_child.hpp"
#include "tandem/runtime/process_probe.hpp"

namespace rt = tandem::runtime;

namespace {

/// Waits (bounded) until the probe of `pid` says `want`.
bool becomes(pid_t pid, rt::ProcessState want) {
  for (int i = 0; i < 200; ++i) {
    if (rt::probe_process(pid) == want) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

}  // namespace

TEST(ProcessProbe, ThisProcessRuns) { EXPECT_EQ(rt::probe_process(getpid()), rt::ProcessState::Running); }

TEST(ProcessProbe, SleepingChildRunsStoppedChildIsStoppedAndContinuedRunsAgain) {
  const pid_t child = tandem::test::sleeping_child();
  ASSERT_GT(child, 0);
  EXPECT_EQ(rt::probe_process(child), rt::ProcessState::Running);
  kill(child, SIGSTOP);
  EXPECT_TRUE(becomes(child, rt::ProcessState::Stopped));
  kill(child, SIGCONT);
  EXPECT_TRUE(becomes(child, rt::ProcessState::Running));
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
}

TEST(ProcessProbe, KilledChildIsGoneAsAZombieAndOnceReaped) {
  const pid_t child = tandem::test::sleeping_child();
  ASSERT_GT(child, 0);
  kill(child, SIGKILL);
  // Not reaped yet: a zombie, which has ended all the same.
  EXPECT_TRUE(becomes(child, rt::ProcessState::Gone));
  waitpid(child, nullptr, 0);
  EXPECT_EQ(rt::probe_process(child), rt::ProcessState::Gone);
}

namespace {

/// The host tag as a forked child computes it; with `new_pid_namespace`, a grandchild in a pid
/// namespace of its own (0 if it cannot be made here: needs root).
uint64_t tag_of_child(bool new_pid_namespace) {
  int fds[2];
  if (pipe(fds) != 0) return 0;
  const pid_t child = fork();
  if (child == 0) {
    uint64_t tag = 0;
    if (!new_pid_namespace) {
      tag = rt::this_host_tag();
    } else if (unshare(CLONE_NEWPID) == 0) {
      const pid_t grandchild = fork();  // the first child of the unsharer lives in the new namespace
      if (grandchild == 0) {
        tag = rt::this_host_tag();
        (void)!write(fds[1], &tag, sizeof tag);
        _exit(0);
      }
      waitpid(grandchild, nullptr, 0);
      _exit(0);
    }
    (void)!write(fds[1], &tag, sizeof tag);
    _exit(0);
  }
  close(fds[1]);
  uint64_t tag = 0;
  if (read(fds[0], &tag, sizeof tag) != static_cast<ssize_t>(sizeof tag)) tag = 0;
  close(fds[0]);
  waitpid(child, nullptr, 0);
  return tag;
}

}  // namespace

TEST(ProcessProbe, HostTagIsSharedWithinAPidNamespaceAndDiffersAcrossThem) {
  const uint64_t here = rt::this_host_tag();
  EXPECT_NE(here, 0u);
  EXPECT_EQ(tag_of_child(false), here);
  const uint64_t other = tag_of_child(true);
  if (other == 0) GTEST_SKIP() << "cannot make a pid namespace here (unshare needs root)";
  EXPECT_NE(other, here) << "a process in another pid namespace cannot probe our pids";
}
