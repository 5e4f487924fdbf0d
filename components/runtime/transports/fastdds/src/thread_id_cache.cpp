// The gettid cache (thread_id_cache.hpp). The executable that links this backend defines
// syscall(); the dynamic linker binds libfastrtps's (and every other library's) calls of
// syscall@GLIBC to it, because a definition in the executable comes first in symbol lookup.
// It is correct for every caller: a thread's id is fixed from its start to its end, the cache
// is per thread (thread_local, so a new thread starts with none), and the child of fork(),
// whose only thread has a new id, clears it (pthread_atfork). Other numbers are forwarded with
// their six argument registers to libc's syscall(), which sets errno as before.
#include "thread_id_cache.hpp"

#include <dlfcn.h>
#include <pthread.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cstdarg>
#include <cstdlib>
#include <cstring>

namespace tandem::transport::fastdds_detail {
namespace {

using SyscallFn = long (*)(long, ...);

// No function-local statics here: their guards may wait on a futex through syscall() itself.
std::atomic<SyscallFn> libc_syscall{nullptr};
std::atomic<int> cache_state{-1};  // -1 not read yet, 0 off, 1 on
std::atomic<uint64_t> kernel_calls{0};
thread_local long cached_tid = 0;

SyscallFn next_syscall() {
  SyscallFn f = libc_syscall.load(std::memory_order_acquire);
  if (f == nullptr) {
    f = reinterpret_cast<SyscallFn>(dlsym(RTLD_NEXT, "syscall"));
    libc_syscall.store(f, std::memory_order_release);
  }
  return f;
}

int read_switch() {
  const char* v = std::getenv("TANDEM_GETTID_CACHE");
  return (v != nullptr && std::strcmp(v, "off") == 0) ? 0 : 1;
}

void clear_in_child() { cached_tid = 0; }
// 0: registered, so the child of fork() clears the cache. Before this initialiser runs it reads
// 0 as well (zero-initialised); no fork happens that early.
const int atfork_registered = pthread_atfork(nullptr, nullptr, clear_in_child);

// The switch is read once at static initialisation, while the process has one thread (getenv
// must not race a later setenv). A call from an earlier initialiser reads it then. Without the
// fork handler the cache stays off: a child would keep its parent's id.
bool cache_on() {
  int s = cache_state.load(std::memory_order_relaxed);
  if (s < 0) {
    s = read_switch();
    cache_state.store(s, std::memory_order_relaxed);
  }
  return s == 1 && atfork_registered == 0;
}
const bool switch_read_at_start = cache_on();

long kernel_gettid() {
  kernel_calls.fetch_add(1, std::memory_order_relaxed);
  return next_syscall()(SYS_gettid);
}

}  // namespace

bool gettid_cache_active() {
  // The interposer is the one bound if a lookup from the global scope finds this definition.
  return switch_read_at_start &&
         reinterpret_cast<void*>(dlsym(RTLD_DEFAULT, "syscall")) == reinterpret_cast<void*>(&::syscall);
}

uint64_t gettid_kernel_calls() { return kernel_calls.load(std::memory_order_relaxed); }

}  // namespace tandem::transport::fastdds_detail

extern "C" long syscall(long number, ...) noexcept {
  namespace d = tandem::transport::fastdds_detail;
  va_list ap;
  va_start(ap, number);
  long a[6];
  for (long& x : a) x = va_arg(ap, long);  // libc's syscall() reads six registers likewise
  va_end(ap);
  if (number == SYS_gettid) {
    if (!d::cache_on()) return d::kernel_gettid();
    if (d::cached_tid == 0) d::cached_tid = d::kernel_gettid();
    return d::cached_tid;
  }
  return d::next_syscall()(number, a[0], a[1], a[2], a[3], a[4], a[5]);
}
