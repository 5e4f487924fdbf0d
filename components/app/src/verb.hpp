// One CLI verb of the tandem executable: each verb lives in its own file (verb_<name>.cpp),
// adds its subcommand and options to the application, and returns the action main() calls
// when that subcommand was given.
#pragma once
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "data_dir.hpp"  // self_exe_path, default_data_file

namespace tandem::app {

struct Verb {
  CLI::App* command = nullptr;
  std::function<int()> run;  // called once, after parsing, if `command` was given
};

Verb add_run_verb(CLI::App& app);
Verb add_launch_verb(CLI::App& app);
Verb add_inject_verb(CLI::App& app);
Verb add_security_verb(CLI::App& app);
Verb add_info_verb(CLI::App& app);
Verb add_record_verb(CLI::App& app);
Verb add_replay_verb(CLI::App& app);
Verb add_campaign_verb(CLI::App& app);
Verb add_report_verb(CLI::App& app);
Verb add_ros2_bridge_verb(CLI::App& app);
Verb add_view_verb(CLI::App& app);
/// components, topics and selfcheck: what this build offers.
std::vector<Verb> add_info_commands(CLI::App& app);

}  // namespace tandem::app
