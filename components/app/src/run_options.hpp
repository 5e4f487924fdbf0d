// The options of a run (`tandem run`, `tandem launch`, `tandem inject --lockstep`), and the one
// codec between them and a `tandem run` command line: the CLI parses with add_run_options, and
// the launcher writes each child's command line with run_argv, which parses back to the same
// RunArgs (tests/components/test_run_plan.cpp checks the round trip).
#pragma once
#include <CLI/CLI.hpp>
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

  bool operator==(const RunArgs&) const = default;
};

/// The options `tandem run` and `tandem launch` share (everything of RunArgs but the
/// deployment, the process, the host, the log prefix and the track file).
void add_run_options(CLI::App& cmd, RunArgs& a);
/// The options only `tandem run` has: --deploy, --process, --log-prefix.
void add_run_process_options(CLI::App& cmd, RunArgs& a);

/// The arguments after `tandem run` that parse (add_run_options + add_run_process_options) back
/// to `a`, host and track file aside (a child hosts one process and plays no track file).
std::vector<std::string> run_argv(const RunArgs& a);
/// Parses the arguments after `tandem run` (the inverse of run_argv); throws CLI::ParseError.
RunArgs parse_run_argv(const std::vector<std::string>& args);

}  // namespace tandem::app
