// tandem: two rotorcraft carrying one cable-suspended payload, as DDS components.
//
//   tandem run     --scenario S [--deploy D] [--process P] ...   host components in this process
//   tandem launch  D --scenario S ...                             start and supervise a deployment
//   tandem components | topics | selfcheck
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <climits>
#include <iostream>

#include "run_host.hpp"
#include "tandem/app/components.hpp"
#include "tandem/transport/selfcheck.hpp"
#include "tandem/transport/topics.hpp"

namespace {

std::string self_exe(const char* argv0) {
  char buf[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n > 0) return std::string(buf, static_cast<std::size_t>(n));
  return argv0;
}

void add_run_options(CLI::App& cmd, tandem::app::RunArgs& a, std::string& mode) {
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
}

}  // namespace

int main(int argc, char** argv) {
  tandem::app::register_builtin_components();
  CLI::App app{"tandem: cooperative cable-suspended payload transport with two rotorcraft, as DDS components"};
  app.require_subcommand(1);

  tandem::app::RunArgs run_args;
  std::string run_mode = "lockstep";
  auto* run = app.add_subcommand("run", "host the components of one deployment process in this process");
  run_args.deploy_path = "deploy/single-process.json";
  add_run_options(*run, run_args, run_mode);
  run->add_option("--deploy", run_args.deploy_path, "deployment file (default: deploy/single-process.json)")
      ->check(CLI::ExistingFile);
  run->add_option("--process", run_args.process, "which process of the deployment to host");
  run->add_option("--log-prefix", run_args.log_prefix, "prefix for messages (set by tandem launch)");

  tandem::app::RunArgs launch_args;
  std::string launch_mode = "lockstep";
  auto* launch = app.add_subcommand("launch", "start every process of a deployment, supervise them, stop all if one fails");
  launch->add_option("deploy", launch_args.deploy_path, "deployment file (deploy/*.json)")->required()->check(CLI::ExistingFile);
  add_run_options(*launch, launch_args, launch_mode);

  auto* comps = app.add_subcommand("components", "list the registered component kinds");
  auto* topics = app.add_subcommand("topics", "print the topic table (idl/topics.json)");

  tandem::transport::SelfCheckOptions check_opts;
  auto* check = app.add_subcommand("selfcheck", "publish every topic over every compiled-in vendor and report what arrived");
  check->add_option("--domain", check_opts.domain_id, "DDS domain id")->check(CLI::Range(0, 232));

  CLI11_PARSE(app, argc, argv);

  if (*run) {
    run_args.mode = *tandem::transport::parse_run_mode(run_mode);
    return tandem::app::run_here(run_args);
  }
  if (*launch) {
    launch_args.mode = *tandem::transport::parse_run_mode(launch_mode);
    return tandem::app::launch(launch_args, self_exe(argv[0]));
  }
  if (*comps) {
    for (const auto& k : tandem::runtime::ComponentRegistry::instance().kinds()) std::cout << k << "\n";
    return 0;
  }
  if (*topics) {
    for (const auto& t : tandem::transport::default_topic_table().topics()) {
      std::cout << t.name << "  " << t.type_name << "  rate " << t.rate_hz << " Hz  qos " << t.qos_lockstep << " / "
                << t.qos_async << "\n";
    }
    return 0;
  }
  if (*check) {
    const auto report = tandem::transport::run_bus_selfcheck(check_opts);
    std::cout << report.to_text();
    return report.ok() ? 0 : 1;
  }
  return 0;
}
