#include "roudi.hpp"

#include <pwd.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "child_process.hpp"
#include "run_host.hpp"  // describe_exit

namespace tandem::app {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

// iceoryx 2.0 on Linux: RouDi's UNIX datagram socket and lock files, its two segments.
constexpr const char* kRouDiSocket = "/tmp/roudi";

std::string user_name() {
  const passwd* pw = getpwuid(geteuid());
  return pw ? pw->pw_name : "";
}

bool wait_exit(pid_t pid, std::chrono::milliseconds bound) {
  const auto until = Clock::now() + bound;
  while (Clock::now() < until) {
    if (waitpid(pid, nullptr, WNOHANG) == pid) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

}  // namespace

bool RouDi::answering() {
  const int fd = socket(AF_UNIX, SOCK_DGRAM, 0);
  if (fd < 0) return false;
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, kRouDiSocket, sizeof(addr.sun_path) - 1);
  const bool ok = connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) == 0;
  close(fd);
  return ok;
}

RouDi::RouDi(const fs::path& run_dir, const std::string& config_toml) {
  if (answering()) return;  // somebody's RouDi: used, never stopped
  if (access(kRouDiExecutable, X_OK) != 0)
    throw std::runtime_error(std::string("shared memory: ") + kRouDiExecutable +
                             " not found (Debian package iceoryx); install it or set TANDEM_SHARED_MEMORY=off");
  fs::create_directories(run_dir);
  const fs::path config = run_dir / "roudi.toml";
  std::ofstream(config) << config_toml;
  log_ = run_dir / "roudi.log";
  pid_ = spawn_child({kRouDiExecutable, "-c", config.string(), "-m", "off", "-l", "warning"}, log_.string(), "launch");
  if (pid_ < 0) throw std::runtime_error("shared memory: fork for iox-roudi failed");
  running_ = true;
  const auto until = Clock::now() + std::chrono::seconds(10);
  while (!answering()) {
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      running_ = false;
      pid_ = -1;
      stop({});
      throw std::runtime_error("shared memory: iox-roudi " + describe_exit(status) + " at start (" + log_.string() + ")");
    }
    if (Clock::now() > until) {
      stop({});
      throw std::runtime_error("shared memory: iox-roudi did not answer on " + std::string(kRouDiSocket) +
                               " within 10 s (" + log_.string() + ")");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

RouDi::~RouDi() { stop({}); }

void RouDi::reaped(int) { running_ = false; }

void RouDi::stop(const std::vector<pid_t>& run_processes) {
  const bool ours = pid_ > 0;
  if (ours && running_) {
    kill(pid_, SIGTERM);
    if (!wait_exit(pid_, std::chrono::seconds(5))) {
      kill(pid_, SIGKILL);
      wait_exit(pid_, std::chrono::seconds(2));
    }
    running_ = false;
  }
  std::error_code ec;
  if (ours) {
    // A RouDi that ended on SIGTERM has removed these; a killed one has not.
    for (const std::string& f : {std::string("/dev/shm/iceoryx_mgmt"), "/dev/shm/" + user_name(), std::string(kRouDiSocket),
                                 std::string("/tmp/roudi.lock"), std::string("/tmp/iox-unique-roudi.lock")})
      if (f != "/dev/shm/") fs::remove(f, ec);
  }
  // Each process's runtime socket: /tmp/iceoryx_rt_<pid>_<start time>[.lock] (Cyclone's name):
  // this run's, and those of processes that no longer exist (a launcher killed with SIGKILL
  // could not remove its processes' sockets; nobody else will).
  for (const auto& e : fs::directory_iterator("/tmp", ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("iceoryx_rt_", 0) != 0) continue;
    const pid_t p = static_cast<pid_t>(std::atol(n.c_str() + std::strlen("iceoryx_rt_")));
    const bool of_run = std::find(run_processes.begin(), run_processes.end(), p) != run_processes.end();
    if (of_run || (p > 0 && kill(p, 0) != 0 && errno == ESRCH)) fs::remove(e.path(), ec);
  }
  pid_ = -1;
}

}  // namespace tandem::app
