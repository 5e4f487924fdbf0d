// The Fast DDS backend's gettid cache (components/runtime/transports/fastdds/src/
// thread_id_cache.hpp): syscall(SYS_gettid) in a process that links the backend is answered
// per thread from one kernel call, with each thread's own id, also in a forked child, and
// every other system call goes through unchanged.
#include <gtest/gtest.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <thread>
#include <vector>

#include "thread_id_cache.hpp"

namespace fd = tandem::transport::fastdds_detail;

TEST(GettidCache, IsBoundForTheWholeProcess) { EXPECT_TRUE(fd::gettid_cache_active()); }

TEST(GettidCache, EachThreadGetsItsOwnIdFromOneKernelCall) {
  constexpr int kThreads = 4;
  std::vector<long> via_syscall(kThreads), via_kernel(kThreads);
  const uint64_t before = fd::gettid_kernel_calls();
  std::vector<std::thread> threads;
  for (int i = 0; i < kThreads; ++i) {
    threads.emplace_back([&, i] {
      long id = 0;
      for (int k = 0; k < 1000; ++k) id = syscall(SYS_gettid);
      via_syscall[i] = id;
      via_kernel[i] = ::gettid();  // glibc's own wrapper: a system call of its own, never syscall()
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(fd::gettid_kernel_calls() - before, static_cast<uint64_t>(kThreads));
  for (int i = 0; i < kThreads; ++i) {
    EXPECT_EQ(via_syscall[i], via_kernel[i]) << "thread " << i;
    for (int j = 0; j < i; ++j) EXPECT_NE(via_syscall[i], via_syscall[j]);
  }
}

TEST(GettidCache, ForkedChildAnswersWithItsOwnId) {
  const long parent = syscall(SYS_gettid);
  ASSERT_EQ(parent, ::gettid());
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) _exit(syscall(SYS_gettid) == ::gettid() && syscall(SYS_gettid) != parent ? 0 : 1);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the child answered with its parent's thread id";
}

TEST(GettidCache, OtherSystemCallsAndTheirErrorsPassThrough) {
  EXPECT_EQ(syscall(SYS_getpid), ::getpid());
  errno = 0;
  EXPECT_EQ(syscall(SYS_close, -1), -1);
  EXPECT_EQ(errno, EBADF);
  int fds[2];
  ASSERT_EQ(syscall(SYS_pipe2, fds, 0), 0);
  const char byte = 'x';
  EXPECT_EQ(syscall(SYS_write, fds[1], &byte, 1), 1);
  char got = 0;
  EXPECT_EQ(syscall(SYS_read, fds[0], &got, 1), 1);
  EXPECT_EQ(got, 'x');
  close(fds[0]);
  close(fds[1]);
}
