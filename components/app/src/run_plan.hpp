// The plan of a run, before anything runs: what `tandem run` does in this process and what
// `tandem launch` starts, decided from the arguments, the scenario and the deployment alone
// (no DDS, no files written), so that tests/components/test_run_plan.cpp checks it whole.
// run_host.cpp executes the plans.
#pragma once
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "deployment.hpp"
#include "run_options.hpp"
#include "tandem/runtime/component.hpp"
#include "tandem/scenario/scenario.hpp"
#include "tandem/transport/transport.hpp"
#include "tandem/transport/vendor.hpp"

namespace tandem::app {

/// The QoS profiles in force, as the recorder's metadata names them.
struct QosSource {
  std::string file;   // "--qos" path, or "qos/profiles.xml (embedded)"
  std::string text;   // the file's text (hashed for the recording)
};
/// Reads `path`, or takes the embedded qos/profiles.xml when none is given.
QosSource read_qos_source(const std::optional<std::string>& path);

/// One component this process hosts, as it is built.
struct HostedComponent {
  runtime::RosterMember member;
  ComponentKind kind = ComponentKind::Other;
  runtime::ComponentContext context;
};

/// What `tandem run` does in this process.
struct RunPlan {
  ProcessSpec process;             // the deployment process hosted here
  transport::Vendor vendor = transport::Vendor::Local;
  uint32_t domain_id = 0;
  transport::RunMode mode = transport::RunMode::Lockstep;
  uint64_t run_id = 0;
  std::string run_name;            // runs/<run_name>/
  std::filesystem::path run_dir;
  bool owner = false;              // publishes RunConfig and writes effective-config.json
  bool whole_run_here = false;     // every roster member runs in this process
  std::vector<runtime::RosterMember> roster;
  std::vector<HostedComponent> components;  // in deployment order: the executor steps them so
  /// Lock-step with digests: the file of each hosted component's per-step digests, by id.
  std::map<uint32_t, std::filesystem::path> digest_files;

  // The executor's options (the callbacks are the host's).
  uint64_t steps = 0;
  uint32_t window_steps = 0;
  uint32_t progress_every_steps = 0;
  double realtime_factor = 1.0;

  // End-of-run duties of this process, besides its components' own end_run.
  /// Async, hosting the cable: warn at the start when the hook coupling is split over processes.
  std::string start_warning;
  /// Lock-step, hosting the controller: say at the end which live tracks were ignored.
  bool report_ignored_live_tracks = false;
  /// The run has a recorder: write counts/written-<process>.json (the recorder's check).
  bool write_written_counts = false;
  /// Async: write counts/async-inputs-<process>.json; hosting the monitor: merge every
  /// process's file into summary.json.
  bool write_async_counts = false;
  bool merge_async_counts = false;
};

/// The deployment of a run: the file, plus the recorder `--record` adds.
Deployment run_deployment(const RunArgs& a);

/// The plan of `tandem run` for `a`; throws config::ConfigError naming the file when the
/// process is not named and the deployment has several, or the vendor is unknown.
RunPlan make_run_plan(const RunArgs& a, const scenario::Scenario& s, const Deployment& d, const QosSource& qos);

/// What `tandem launch` starts: one `tandem run` per process of this host.
struct LaunchPlan {
  struct Child {
    std::string process;
    RunArgs args;  // its command line is run_argv(args)
  };
  std::string run_name;
  std::filesystem::path run_dir;
  uint64_t run_id = 0;
  std::vector<Child> children;
  /// Every process of the run is started here and one hosts a recorder: check the recording
  /// against every process's written counts after all have ended.
  bool check_recording = false;
  std::filesystem::path recording_file;
};

/// The plan of `tandem launch`. `now_realtime_ns` seeds a fresh run id when there is neither
/// --run-id nor --host. Throws config::ConfigError for a deployment that places processes on
/// hosts when no --host is given, or a host without processes.
LaunchPlan make_launch_plan(const RunArgs& a, const scenario::Scenario& s, const Deployment& d,
                            int64_t now_realtime_ns);

/// The run id every process of one run shares, unless one is given: tandem/* samples of other
/// runs on the domain are ignored by it. Derived from the configuration alone, so that
/// processes started separately (by hand, or by the launchers of several hosts) agree.
uint64_t config_run_id(const scenario::Scenario& s, uint32_t domain);

/// The recorder `--record` adds, with the same id on every process of a run: in the
/// deployment's recorder_process, else in a process of its own (the one process if only one).
void add_recorder(Deployment& d, const std::string& file);

}  // namespace tandem::app
