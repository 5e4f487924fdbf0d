// Runs the tandem_bus_check tool on this process's test domain (so parallel ctest jobs never
// share a domain) and passes its exit code through.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include "test_domain.hpp"

int main() {
  const std::string domain = std::to_string(tandem::test::test_domain());
  std::fflush(stdout);
  // The domain lock stays with this process, which waits for the tool to finish.
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl(TANDEM_BUS_CHECK, TANDEM_BUS_CHECK, "--domain", domain.c_str(), static_cast<char*>(nullptr));
    std::perror("execl " TANDEM_BUS_CHECK);
    ::_exit(127);
  }
  int status = 0;
  if (pid < 0 || ::waitpid(pid, &status, 0) < 0) return 127;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}
