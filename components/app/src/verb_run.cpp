// `tandem run` and the options it shares with `tandem launch`.
#include <memory>

#include "run_host.hpp"
#include "verb.hpp"
#include "verb_run_options.hpp"

namespace tandem::app {

void add_run_options(CLI::App& cmd, RunArgs& a, std::string& mode) {
  cmd.add_option("--scenario", a.scenario_path, "scenario file (scenarios/*.json)")->required()->check(CLI::ExistingFile);
  cmd.add_option("--dds", a.dds, "vendor for processes whose deployment says \"default\": fastdds, cyclonedds or local "
                                  "(default: $TANDEM_DDS, else cyclonedds)")
      ->check(CLI::IsMember({"fastdds", "cyclonedds", "local"}));
  cmd.add_option("--domain", a.domain, "DDS domain id (default: the deployment's)")->check(CLI::Range(0, 232));
  cmd.add_option("--qos", a.qos_path, "QoS profile file (default: the embedded qos/profiles.xml)")->check(CLI::ExistingFile);
  cmd.add_option("--mode", mode, "lockstep (deterministic) or async (wall-clock paced)")
      ->check(CLI::IsMember({"lockstep", "async"}));
  cmd.add_option("--duration-s", a.duration_s, "simulated seconds (default: the scenario's)")->check(CLI::PositiveNumber);
  cmd.add_option("--rtf", a.realtime_factor, "async runs: real-time factor (simulated s per wall s)")->check(CLI::PositiveNumber);
  cmd.add_option("--runs-dir", a.runs_dir, "where run outputs go (runs/<name>/)");
  cmd.add_option("--name", a.name, "run name (default: <scenario>-<deployment>)");
  cmd.add_option("--run-id", a.run_id, "run id shared by every process of one run (set by tandem launch)");
  cmd.add_option("--set", a.overrides, "override a scenario value: dotted.path=json-value (repeatable)");
  cmd.add_flag("!--no-progress", a.progress, "do not show progress");
  cmd.add_flag("!--no-digests", a.digests, "do not write per-step state digests");
  cmd.add_option("--record", a.record, "record the run's DDS traffic to an MCAP file (add a recorder component; "
                                       "\"\" = runs/<name>/run.mcap)")
      ->expected(0, 1)
      ->default_str("");
}

Verb add_run_verb(CLI::App& app) {
  struct State {
    RunArgs args;
    std::string mode = "lockstep";
  };
  auto s = std::make_shared<State>();
  auto* run = app.add_subcommand("run", "host the components of one deployment process in this process");
  s->args.deploy_path = "deploy/single-process.json";
  add_run_options(*run, s->args, s->mode);
  run->add_option("--deploy", s->args.deploy_path, "deployment file (default: deploy/single-process.json)")
      ->check(CLI::ExistingFile);
  run->add_option("--process", s->args.process, "which process of the deployment to host");
  run->add_option("--log-prefix", s->args.log_prefix, "prefix for messages (set by tandem launch)");
  return {run, [s] {
            s->args.mode = *transport::parse_run_mode(s->mode);
            return run_here(s->args);
          }};
}

}  // namespace tandem::app
