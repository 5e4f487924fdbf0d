// iceoryx's RouDi daemon for a `tandem launch` whose Cyclone processes share memory
// (NetworkConfig::shared_memory_daemon): found running, or started for the run and stopped at
// its end. Bound to nothing on the network: RouDi talks through UNIX sockets in /tmp and
// segments in /dev/shm.
//
// Consumes the run directory and the RouDi configuration (the Cyclone backend's, sized from the
// topic types); produces a running RouDi, the pid to supervise, and, at the end, a machine
// without what this run left in /tmp and /dev/shm.
#pragma once
#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace tandem::app {

/// The iox-roudi executable (Debian package iceoryx).
inline constexpr const char* kRouDiExecutable = "/usr/bin/iox-roudi";

class RouDi {
 public:
  /// Whether a RouDi answers on this machine: its socket /tmp/roudi accepts a connection.
  static bool answering();

  /// Uses a RouDi that answers; otherwise writes `config_toml` to run_dir/roudi.toml and starts
  /// iox-roudi with it (log: run_dir/roudi.log; process monitoring off, so a member that a
  /// loaded machine keeps from running for 1.5 s is not unregistered), and waits up to 10 s for
  /// it to answer. Throws std::runtime_error naming what failed (and the log).
  RouDi(const std::filesystem::path& run_dir, const std::string& config_toml);
  ~RouDi();
  RouDi(const RouDi&) = delete;
  RouDi& operator=(const RouDi&) = delete;

  /// The started RouDi's pid (to supervise), -1 when one was found running.
  pid_t pid() const { return pid_; }
  /// The supervisor reaped it (it died during the run).
  void reaped(int status);

  /// Ends the run's use of shared memory: stops the RouDi this object started (SIGTERM, SIGKILL
  /// after 5 s) and removes what it leaves when killed (/dev/shm/iceoryx_mgmt, the payload
  /// segment /dev/shm/<user>, /tmp/roudi, /tmp/roudi.lock, /tmp/iox-unique-roudi.lock), and the
  /// runtime sockets of the run's processes and of processes that have ended
  /// (/tmp/iceoryx_rt_<pid>_*), which iceoryx leaves behind when a process is killed. A RouDi
  /// found running is left running. Idempotent.
  void stop(const std::vector<pid_t>& run_processes);

 private:
  pid_t pid_ = -1;
  bool running_ = false;
  std::filesystem::path log_;
};

}  // namespace tandem::app
