// `tandem security init DIR [--deploy FILE]`: a test PKI and signed documents for secured runs
// (`tandem launch DEPLOY --secure DIR`). The identities and their permissions follow the
// deployment and the topic table's `writers` (security_plan.hpp); components/security makes them.
#include <iostream>
#include <memory>

#include "deployment.hpp"
#include "security_plan.hpp"
#include "verb.hpp"

namespace tandem::app {

Verb add_security_verb(CLI::App& app) {
  struct State {
    std::string dir;
    std::string deploy;  // empty: deploy/per-component.json of the data directory
    std::vector<std::string> obstacle_sources;
    int days = 3650;
  };
  auto s = std::make_shared<State>();
  auto* security = app.add_subcommand("security", "DDS Security: make the PKI and signed documents of secured runs");
  security->require_subcommand(1);
  auto* init = security->add_subcommand(
      "init", "create a CA, one identity per process of a deployment (per vendor), the recorder's and external "
              "sources' identities, governance and signed permissions in DIR");
  init->add_option("dir", s->dir, "output directory (created; files of the same names are replaced)")->required();
  init->add_option("--deploy", s->deploy, "deployment whose processes get identities (default: deploy/per-component.json of the data directory)")
      ->check(CLI::ExistingFile);
  init->add_option("--obstacle-source", s->obstacle_sources,
                   "also make an identity NAME that may write obstacle tracks (an external source; repeatable)");
  init->add_option("--days", s->days, "validity of every certificate and permission, in days")->check(CLI::Range(1, 36500));
  return {security, [s] {
            try {
              if (s->deploy.empty()) s->deploy = default_data_file("deploy/per-component.json");
              const Deployment d = load_deployment(s->deploy);
              security::PkiSpec spec = security_plan(d, transport::default_topic_table(), s->obstacle_sources);
              spec.validity_days = s->days;
              security::create_pki(s->dir, spec);
              std::cout << "security: " << spec.identities.size() << " identities for " << d.name << " in " << s->dir
                        << " (CA ca.cert.pem, governance-encrypt.p7s, manifest pki.json)\n";
              return 0;
            } catch (const std::exception& e) {
              std::cerr << "security init: error: " << e.what() << "\n";
              return 1;
            }
          }};
}

}  // namespace tandem::app
