#include "test_domain.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace tandem::test {

namespace {
uint32_t acquire() {
  if (const char* env = std::getenv("TANDEM_TEST_DOMAIN"); env && *env) {
    return static_cast<uint32_t>(std::stoul(env));
  }
  for (uint32_t d = kFirstDomain; d < kFirstDomain + kDomainCount; ++d) {
    const std::string path = "/tmp/tandem-test-domain-" + std::to_string(d) + ".lock";
    const int fd = ::open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
      return d;  // fd intentionally kept open: the lock lives as long as the process
    }
    ::close(fd);
  }
  throw std::runtime_error("test_domain: all test domain ids are taken");
}
}  // namespace

uint32_t test_domain() {
  static const uint32_t domain = acquire();
  return domain;
}

}  // namespace tandem::test
