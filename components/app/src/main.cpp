// tandem: two rotorcraft carrying one cable-suspended payload, as DDS components.
// The composition root's entry point: every verb lives in its own verb_*.cpp and is listed here.
#include <CLI/CLI.hpp>
#include <string>

#include "tandem/app/builtin_components.hpp"
#include "tandem/transport/vendor.hpp"
#include "verb.hpp"

#if !defined(TANDEM_VERSION) || !defined(TANDEM_GIT_COMMIT)
#error "TANDEM_VERSION and TANDEM_GIT_COMMIT are set by components/app/CMakeLists.txt"
#endif

namespace {

/// `tandem --version`: the project's version, the commit it was configured from, and the
/// version of every vendor library compiled in.
std::string version_text() {
  std::string text = std::string("tandem ") + TANDEM_VERSION + " (commit " + TANDEM_GIT_COMMIT + ")";
  for (const auto v : tandem::transport::available_vendors()) {
    if (v == tandem::transport::Vendor::Local) continue;
    text += std::string("\n") + tandem::transport::to_string(v) + ": " + tandem::transport::vendor_version(v);
  }
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace tandem::app;
  register_builtin_components();
  CLI::App app{"tandem: cooperative cable-suspended payload transport with two rotorcraft, as DDS components"};
  app.require_subcommand(1);
  app.set_version_flag("--version", version_text(), "print the version, the commit and the DDS vendors' versions");

  std::vector<Verb> verbs = {add_run_verb(app),    add_launch_verb(app), add_inject_verb(app),   add_security_verb(app),
                             add_record_verb(app), add_info_verb(app),   add_replay_verb(app),   add_campaign_verb(app),
                             add_report_verb(app),  add_view_verb(app), add_ros2_bridge_verb(app)};
  for (auto& v : add_info_commands(app)) verbs.push_back(std::move(v));

  CLI11_PARSE(app, argc, argv);
  for (const auto& v : verbs) {
    if (v.command->parsed()) return v.run();
  }
  return 0;
}
