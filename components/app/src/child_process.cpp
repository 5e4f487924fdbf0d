#include "child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <cstdio>

namespace tandem::app {

pid_t spawn_child(const std::vector<std::string>& argv, const std::optional<std::string>& log, const std::string& who) {
  // Everything the child needs is made before fork: after it, the child only makes system calls.
  std::vector<std::string> args = argv;
  std::vector<char*> cargv;
  for (auto& s : args) cargv.push_back(s.data());
  cargv.push_back(nullptr);
  const std::string exec_error = who + ": execv";
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid != 0) return pid;  // the parent (or -1: fork failed)
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() != parent) _exit(1);  // the parent died before the line above
  if (log) {
    const int fd = open(log->c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      close(fd);
    }
  }
  execv(cargv[0], cargv.data());
  std::perror(exec_error.c_str());
  _exit(127);
}

}  // namespace tandem::app
