#include "run_options.hpp"

#include <cstdio>

namespace tandem::app {

namespace {

/// A double as the shortest text that parses back to the same value.
std::string exact(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

void add_run_options(CLI::App& cmd, RunArgs& a) {
  cmd.add_option("--scenario", a.scenario_path, "scenario file (scenarios/*.json)")->required()->check(CLI::ExistingFile);
  cmd.add_option("--dds", a.dds, "vendor for processes whose deployment says \"default\": fastdds, cyclonedds or local "
                                  "(default: $TANDEM_DDS, else cyclonedds)")
      ->check(CLI::IsMember({"fastdds", "cyclonedds", "local"}));
  cmd.add_option("--domain", a.domain, "DDS domain id (default: the deployment's)")->check(CLI::Range(0, 232));
  cmd.add_option("--qos", a.qos_path, "QoS profile file (default: the embedded qos/profiles.xml)")->check(CLI::ExistingFile);
  cmd.add_option_function<std::string>(
         "--mode", [&a](const std::string& m) { a.mode = *transport::parse_run_mode(m); },
         "lockstep (deterministic, the default) or async (wall-clock paced)")
      ->check(CLI::IsMember({"lockstep", "async"}));
  cmd.add_option("--duration-s", a.duration_s, "simulated seconds (default: the scenario's)")->check(CLI::PositiveNumber);
  cmd.add_option("--rtf", a.realtime_factor, "async runs: real-time factor (simulated s per wall s)")->check(CLI::PositiveNumber);
  cmd.add_option("--runs-dir", a.runs_dir, "where run outputs go (runs/<name>/)");
  cmd.add_option("--name", a.name, "run name (default: <scenario>-<deployment>)");
  cmd.add_option("--run-id", a.run_id,
                 "run id shared by every process of one run (launch passes it to the processes it starts; across "
                 "hosts give every host's launch the same one, or none: see deploy/README.md)");
  cmd.add_option("--set", a.overrides, "override a scenario value: dotted.path=json-value (repeatable)");
  cmd.add_flag("!--no-progress", a.progress, "do not show progress");
  cmd.add_option("--secure", a.secure_dir,
                 "run secured with DDS Security: the directory made by `tandem security init` for this deployment")
      ->check(CLI::ExistingDirectory);
  cmd.add_flag("!--no-digests", a.digests, "do not write per-step state digests");
  cmd.add_option("--record", a.record, "record the run's DDS traffic to an MCAP file (add a recorder component; "
                                       "\"\" = runs/<name>/run.mcap)")
      ->expected(0, 1)
      ->default_str("");
}

void add_run_process_options(CLI::App& cmd, RunArgs& a) {
  cmd.add_option("--deploy", a.deploy_path, "deployment file (default: deploy/single-process.json of the data directory)")
      ->check(CLI::ExistingFile);
  cmd.add_option("--process", a.process, "which process of the deployment to host");
  cmd.add_option("--log-prefix", a.log_prefix, "prefix for messages (set by tandem launch)");
}

std::vector<std::string> run_argv(const RunArgs& a) {
  std::vector<std::string> v = {"--scenario", a.scenario_path, "--deploy", a.deploy_path,
                                "--runs-dir", a.runs_dir, "--mode", transport::to_string(a.mode),
                                "--rtf", exact(a.realtime_factor)};
  auto opt = [&v](const char* flag, const auto& value) {
    if (value) v.insert(v.end(), {flag, *value});
  };
  opt("--process", a.process);
  opt("--name", a.name);
  if (a.run_id) v.insert(v.end(), {"--run-id", std::to_string(*a.run_id)});
  if (!a.log_prefix.empty()) v.insert(v.end(), {"--log-prefix", a.log_prefix});
  opt("--dds", a.dds);
  if (a.domain) v.insert(v.end(), {"--domain", std::to_string(*a.domain)});
  opt("--qos", a.qos_path);
  opt("--secure", a.secure_dir);
  if (a.duration_s) v.insert(v.end(), {"--duration-s", exact(*a.duration_s)});
  for (const auto& o : a.overrides) v.insert(v.end(), {"--set", o});
  if (!a.progress) v.push_back("--no-progress");
  if (!a.digests) v.push_back("--no-digests");
  opt("--record", a.record);
  return v;
}

RunArgs parse_run_argv(const std::vector<std::string>& args) {
  CLI::App app("tandem run");
  RunArgs a;
  add_run_options(app, a);
  add_run_process_options(app, a);
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 parses a reversed vector
  app.parse(reversed);
  return a;
}

}  // namespace tandem::app
