// `tandem components`, `tandem topics` and `tandem selfcheck`: what this build offers.
#include <iostream>
#include <memory>

#include "tandem/runtime/component.hpp"
#include "tandem/transport/selfcheck.hpp"
#include "tandem/transport/topics.hpp"
#include "verb.hpp"

namespace tandem::app {

std::vector<Verb> add_info_commands(CLI::App& app) {
  std::vector<Verb> verbs;
  verbs.push_back({app.add_subcommand("components", "list the registered component kinds"), [] {
                     for (const auto& k : runtime::ComponentRegistry::instance().kinds()) std::cout << k << "\n";
                     return 0;
                   }});
  verbs.push_back({app.add_subcommand("topics", "print the topic table (idl/topics.json)"), [] {
                     for (const auto& t : transport::default_topic_table().topics()) {
                       std::cout << t.name << "  " << t.type_name << "  rate " << t.rate_hz << " Hz  qos "
                                 << t.qos_lockstep << " / " << t.qos_async << "\n";
                     }
                     return 0;
                   }});
  auto opts = std::make_shared<transport::SelfCheckOptions>();
  auto* check =
      app.add_subcommand("selfcheck", "publish every topic over every compiled-in vendor and report what arrived");
  check->add_option("--domain", opts->domain_id, "DDS domain id")->check(CLI::Range(0, 232));
  verbs.push_back({check, [opts] {
                     const auto report = transport::run_bus_selfcheck(*opts);
                     std::cout << report.to_text();
                     return report.ok() ? 0 : 1;
                   }});
  return verbs;
}

}  // namespace tandem::app
