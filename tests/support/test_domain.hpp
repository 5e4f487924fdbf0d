// Hands every concurrently running test process its own DDS domain id, so that parallel
// ctest jobs never see each other's participants.
#pragma once
#include <cstdint>

namespace tandem::test {

/// The domain id this process holds for its whole life. The first call takes an exclusive
/// lock on /tmp/tandem-test-domain-<id>.lock for the first free id in [kFirstDomain,
/// kFirstDomain + kDomainCount); the lock is released by the kernel when the process exits,
/// even on kill -9. TANDEM_TEST_DOMAIN, when set (by a parent test that spawns children),
/// is used as is.
uint32_t test_domain();

inline constexpr uint32_t kFirstDomain = 10;
inline constexpr uint32_t kDomainCount = 200;

}  // namespace tandem::test
