// `tandem launch`: executes the LaunchPlan: checks every process's configuration, starts one
// `tandem run` per process of this host (their command lines from run_argv), supervises them,
// and once all have ended merges their async counts and checks the recording. Where the run's
// Cyclone processes share memory (shared_memory_daemon_wanted), it first starts iceoryx's RouDi
// (or uses one that runs), supervises it beside them and stops it at the end.
#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
#include <thread>

#include "async_counts.hpp"
#include "child_process.hpp"
#include "deployment.hpp"
#include "roudi.hpp"
#include "run_host.hpp"
#include "run_plan.hpp"
#include "security_plan.hpp"
#include "tandem/common/json_reader.hpp"
#include "tandem/recorder/raw_recorder.hpp"
#include "tandem/recorder/recorder_component.hpp"
#include "tandem/runtime/membership.hpp"
#include "tandem/transport/qos_loader.hpp"
#include "tandem/transport/vendor.hpp"
#include "tandem/transport/wall_clock.hpp"

namespace tandem::app {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

volatile sig_atomic_t g_stop_signal = 0;
void on_stop_signal(int sig) { g_stop_signal = sig; }

struct Child {
  std::string process;
  pid_t pid = -1;
  bool running = true;
  int status = 0;
};

bool failed(int status) { return !(WIFEXITED(status) && WEXITSTATUS(status) == 0); }

/// Waits until every child has ended. When one fails, the others detect the loss themselves
/// (naming it) within `lease`; 1.5 s after that the rest are killed. SIGINT or SIGTERM to the
/// launcher passes SIGTERM on, and kills what still runs 3 s later. Returns the first failure
/// in words, empty when every child exited 0. A RouDi of the run (`roudi`) that ends while
/// children run fails the run at once: its processes cannot exchange samples without it.
std::string supervise(std::vector<Child>& children, std::chrono::nanoseconds lease, RouDi* roudi) {
  std::string first_failure;
  std::optional<Clock::time_point> kill_at;
  for (;;) {
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid > 0 && roudi && pid == roudi->pid()) {
      roudi->reaped(status);
      if (first_failure.empty()) {
        first_failure = "iox-roudi (the shared-memory daemon of the run) " + describe_exit(status);
        for (auto& c : children)
          if (c.running) kill(c.pid, SIGTERM);
        kill_at = Clock::now() + std::chrono::seconds(3);
      }
    } else if (pid > 0) {
      for (auto& c : children) {
        if (c.pid != pid) continue;
        c.running = false;
        c.status = status;
        if (failed(status) && first_failure.empty()) {
          first_failure = "process " + c.process + " " + describe_exit(status);
          kill_at = Clock::now() + lease + std::chrono::milliseconds(1500);
        }
      }
    }
    if (g_stop_signal && !kill_at) {
      first_failure = std::string("launcher interrupted by signal ") + strsignal(g_stop_signal);
      for (auto& c : children)
        if (c.running) kill(c.pid, SIGTERM);
      kill_at = Clock::now() + std::chrono::seconds(3);
    }
    if (std::none_of(children.begin(), children.end(), [](const Child& c) { return c.running; })) return first_failure;
    if (kill_at && Clock::now() > *kill_at) {
      for (auto& c : children)
        if (c.running) kill(c.pid, SIGKILL);
    }
    if (pid <= 0) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

/// Every process of this host has ended: the summary gets all their async input counts.
void merge_async_counts(const LaunchPlan& plan, const Deployment& deploy) {
  const fs::path summary_file = plan.run_dir / "summary.json";
  if (!fs::exists(summary_file)) return;
  try {
    const nlohmann::json s = merge_async_input_counts_into_summary(plan.run_dir, deploy, plan.run_id, "tandem launch");
    const auto& ai = s.at("async_inputs");
    std::cerr << "launch: async inputs of " << ai.at("by_process").size() << " processes: " << ai.at("stale_iterations")
              << " stale iterations, " << ai.at("deadline_misses") << " deadline misses, " << ai.at("samples_rejected")
              << " samples rejected (" << summary_file.string() << ")\n";
    if (!ai.at("processes_missing").empty())
      std::cerr << "launch: no async input counts from " << ai.at("processes_missing").dump() << "\n";
    for (const auto& [p, why] : ai.at("processes_unreadable").items())
      std::cerr << "launch: async input counts of " << p << ": " << why.get<std::string>() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "launch: async input counts not merged into " << summary_file.string() << ": " << e.what() << "\n";
  }
}

/// Every process wrote what its producers wrote, the recorder what it recorded: the recording
/// against all of them (recorder::check_recording_counts). Returns false when it failed.
bool check_recording(const LaunchPlan& plan, transport::RunMode mode) {
  const fs::path counts = plan.run_dir / "counts";
  recorder::TopicKeyCounts written;
  for (const auto& c : plan.children)
    for (const auto& [tk, n] : recorder::read_counts((counts / ("written-" + c.process + ".json")).string()))
      written[tk] += n;
  const recorder::TopicKeyCounts recorded = recorder::read_counts((counts / "recorded.json").string());
  std::vector<std::string> topics;
  for (const auto& t : transport::default_topic_table().topics()) topics.push_back(t.name);
  const runtime::EndReport check = recorder::check_recording_counts(written, recorded, topics, mode);
  for (const auto& line : check.log) std::cerr << "launch: " << line << "\n";
  if (check.failure) return false;
  uint64_t total = 0;
  for (const auto& [tk, n] : recorded) total += n;
  std::error_code ec;
  const auto bytes = fs::file_size(plan.recording_file, ec);
  std::cerr << "launch: recorded " << plan.recording_file.string() << ": " << (ec ? 0 : bytes) << " bytes, " << total
            << " messages\n";
  return true;
}

/// The RouDi configuration when this launch runs its Cyclone processes with iceoryx
/// (shared_memory_daemon_wanted), else nullopt: TANDEM_ICEORYX (on/off; unset: the vendor
/// file's default), never with TANDEM_SHARED_MEMORY=off or DDS Security, and only when at least
/// two processes of this host are of a vendor whose shared memory needs RouDi and may use
/// same-host shared memory (a deployment that names no hosts). The configuration is that
/// vendor's, sized for every process of this host.
std::optional<std::string> shared_memory_daemon_wanted(const RunArgs& a, const LaunchPlan& plan,
                                                       const Deployment& deploy) {
  if (!env_switch_on("TANDEM_SHARED_MEMORY") || a.secure_dir) return std::nullopt;
  // Set: the switch decides for every process; unset: each vendor's default.
  const bool forced = std::getenv("TANDEM_ICEORYX") != nullptr;
  const bool forced_on = forced && env_switch_on("TANDEM_ICEORYX");
  std::size_t n = 0;
  std::string (*config)(std::size_t processes) = nullptr;
  for (const auto& c : plan.children) {
    const ProcessSpec& p = deploy.process(c.process);
    const transport::Vendor v = resolve_vendor(p.vendor, a.dds, deploy.file + ": process " + p.name);
    const transport::VendorCapabilities caps = transport::vendor_capabilities(v);
    if (!caps.shared_memory_needs_roudi || (p.network && !p.network->same_host_shared_memory)) continue;
    if (forced ? !forced_on : !caps.shared_memory_daemon_default_on) continue;
    ++n;
    if (!config) config = caps.roudi_config;
  }
  if (n < 2) return std::nullopt;
  return config ? config(plan.children.size()) : std::string();
}

}  // namespace

std::string describe_exit(int status) {
  if (WIFEXITED(status)) return "exited with code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("was killed by signal ") + strsignal(WTERMSIG(status));
  return "ended";
}

int launch(const RunArgs& a, const std::string& self_exe) {
  std::vector<Child> children;
  std::optional<RouDi> roudi;  // outlives the children: stopped after them, also on failure
  const auto end_shared_memory = [&] {
    if (!roudi) return;
    std::vector<pid_t> pids;
    for (const auto& c : children) pids.push_back(c.pid);
    roudi->stop(pids);
  };
  try {
    // Check everything before starting anything: a bad file must not leave half a run behind.
    const scenario::Scenario scenario = scenario::load_scenario(a.scenario_path, a.overrides, a.duration_s);
    const Deployment deploy = run_deployment(a);
    if (a.host) check_host_is_here(deploy, *a.host);
    const LaunchPlan plan = make_launch_plan(a, scenario, deploy, transport::realtime_ns());
    for (const auto& c : plan.children) {
      const ProcessSpec& p = deploy.process(c.process);
      const transport::Vendor vendor = resolve_vendor(p.vendor, a.dds, deploy.file + ": process " + p.name);
      if (a.secure_dir) process_security(*a.secure_dir, deploy, p, vendor);
    }
    const transport::QosProfiles qos_profiles = transport::load_qos_or_default(a.qos_path);
    transport::default_topic_table().check_profiles(qos_profiles);

    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    // Shared memory between the Cyclone processes: RouDi first (found or started), and the
    // children told so through the environment they inherit.
    if (const auto roudi_config = shared_memory_daemon_wanted(a, plan, deploy)) {
      roudi.emplace(plan.run_dir, *roudi_config);
      setenv("TANDEM_SHARED_MEMORY_DAEMON", "iceoryx", 1);
      std::cerr << "launch: shared memory through iceoryx (" << (roudi->pid() > 0 ? "iox-roudi started, " : "")
                << "RouDi at /tmp/roudi)\n";
    } else {
      unsetenv("TANDEM_SHARED_MEMORY_DAEMON");
    }
    for (const auto& c : plan.children) {
      std::vector<std::string> argv = {self_exe, "run"};
      for (auto& arg : run_argv(c.args)) argv.push_back(std::move(arg));
      const pid_t pid = spawn_child(argv, std::nullopt, "launch");
      if (pid < 0) throw std::runtime_error("launch: fork failed");
      children.push_back({c.process, pid});
    }

    const auto lease =
        runtime::Membership::lease_of(transport::default_topic_table().qos("tandem/progress", a.mode, qos_profiles));
    const std::string first_failure = supervise(children, lease, roudi ? &*roudi : nullptr);
    end_shared_memory();
    if (a.mode == transport::RunMode::Async) merge_async_counts(plan, deploy);
    if (!first_failure.empty()) {
      std::cerr << "launch: " << first_failure << "\n";
      for (const auto& c : children) std::cerr << "launch:   " << c.process << " " << describe_exit(c.status) << "\n";
      return 2;
    }
    if (plan.check_recording && !check_recording(plan, a.mode)) return 2;
    return 0;
  } catch (const std::exception& e) {
    for (auto& c : children)
      if (c.running) kill(c.pid, SIGKILL);
    for (auto& c : children)
      if (c.running) waitpid(c.pid, nullptr, 0);
    end_shared_memory();
    std::cerr << "launch: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace tandem::app
