// tandem: two rotorcraft carrying one cable-suspended payload, as DDS components.
// The composition root's entry point: every verb lives in its own verb_*.cpp and is listed here.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <climits>

#include "tandem/app/builtin_components.hpp"
#include "verb.hpp"

namespace tandem::app {

std::string self_exe_path() {
  char buf[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n > 0) return std::string(buf, static_cast<std::size_t>(n));
  return "tandem";
}

}  // namespace tandem::app

int main(int argc, char** argv) {
  using namespace tandem::app;
  register_builtin_components();
  CLI::App app{"tandem: cooperative cable-suspended payload transport with two rotorcraft, as DDS components"};
  app.require_subcommand(1);

  std::vector<Verb> verbs = {add_run_verb(app),    add_launch_verb(app), add_inject_verb(app),   add_security_verb(app),
                             add_record_verb(app), add_info_verb(app),   add_replay_verb(app),   add_campaign_verb(app),
                             add_report_verb(app)};
  for (auto& v : add_info_commands(app)) verbs.push_back(std::move(v));

  CLI11_PARSE(app, argc, argv);
  for (const auto& v : verbs) {
    if (v.command->parsed()) return v.run();
  }
  return 0;
}
