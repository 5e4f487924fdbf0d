// Internal to the Fast DDS backend: this process answers syscall(SYS_gettid) from a per-thread
// cache (thread_id_cache.cpp). Debian's libfastrtps 2.9.1 is built with its asserts kept (no
// NDEBUG), and every WriterProxy method of a reliable reader then asserts that the reader's
// mutex belongs to the calling thread, comparing its owner with syscall(SYS_gettid)
// (WriterProxy::get_thread_id, SHOULD_DEBUG_LINUX in WriterProxy.cpp): about 250 system calls
// per lock-step step of a one-process run, the largest cost of that run on a VM where every
// system call is expensive (docs/performance.md). A thread's id never changes while it runs,
// so the answer is the same; every other system call goes to libc's syscall() unchanged.
#pragma once
#include <cstdint>

namespace tandem::transport::fastdds_detail {

/// True when syscall(SYS_gettid) in this process is answered by the cache: the executable
/// exports the interposer (it links this backend) and TANDEM_GETTID_CACHE is not "off".
bool gettid_cache_active();

/// How many times this process asked the kernel for a thread id through syscall() (each
/// thread once with the cache; every call without it). For the backend's tests.
uint64_t gettid_kernel_calls();

}  // namespace tandem::transport::fastdds_detail
