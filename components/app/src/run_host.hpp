// `tandem run` and `tandem launch`: host components in this process, or start and supervise
// the processes of a deployment.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "tandem/transport/topics.hpp"

namespace tandem::app {

struct RunArgs {
  std::string scenario_path;
  std::string deploy_path;
  std::optional<std::string> process;   // which process of the deployment to host
  std::optional<std::string> host;      // launch: only the processes of this host
  std::optional<std::string> dds;       // replaces "default" vendors (also TANDEM_DDS)
  std::optional<uint32_t> domain;       // replaces the deployment's domain
  std::optional<std::string> qos_path;  // replaces the embedded qos/profiles.xml
  transport::RunMode mode = transport::RunMode::Lockstep;
  std::optional<double> duration_s;     // replaces the scenario's duration
  double realtime_factor = 1.0;         // async pacing
  std::string runs_dir = "runs";
  std::optional<std::string> name;      // run name: runs/<name>/
  std::optional<uint64_t> run_id;       // set by the launcher; otherwise derived
  std::vector<std::string> overrides;   // --set json.path=value
  bool progress = true;                 // show progress (the launcher keeps it to one process)
  bool digests = true;                  // write runs/<name>/digests/<component>.u64
  std::string log_prefix;               // "[process] " on every message of a launched process
  std::optional<std::string> secure_dir;  // DDS Security: the directory of tandem security init
  std::optional<std::string> track_file;  // tandem inject --lockstep: the file every track_player here plays
  /// Adds a recorder component (kind "recorder") to the deployment: in its own process when the
  /// deployment has several, else beside the others. Empty path = runs/<name>/run.mcap.
  std::optional<std::string> record;
};

/// The recorder `--record` adds, with the same id on every process of a run.
struct Deployment;
void add_recorder(Deployment& d, const std::string& file);

/// Hosts the chosen process's components; returns the exit code (0 done, 2 aborted, 1 error).
int run_here(const RunArgs& args);

/// Starts one `tandem run` per process of the deployment (with `host`: per process of that
/// host) and supervises them: when one fails, the others get the Progress lease plus 1.5 s to
/// abort by themselves (naming the culprit), then the rest are terminated. Returns 0 only if
/// every process exited 0.
///
/// Run id: `run_id` if given; otherwise, with `host`, derived from the configuration (the
/// scenario's config hash and the domain, like `tandem run`), so the launchers of every host
/// agree without talking to each other; without `host`, fresh from the wall clock.
int launch(const RunArgs& args, const std::string& self_exe);

/// "exited with code 3", "was killed by signal Killed": a child's waitpid status in words.
std::string describe_exit(int status);

}  // namespace tandem::app
