// `tandem launch DEPLOY`: start every process of a deployment and supervise them.
#include <memory>

#include "run_host.hpp"
#include "run_options.hpp"
#include "verb.hpp"

namespace tandem::app {

Verb add_launch_verb(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  auto* launch = app.add_subcommand("launch", "start every process of a deployment, supervise them, stop all if one fails");
  launch->add_option("deploy", a->deploy_path, "deployment file (deploy/*.json)")->required()->check(CLI::ExistingFile);
  add_run_options(*launch, *a);
  launch->add_option("--host", a->host,
                     "start only the processes of this host of the deployment's network block (one command per "
                     "machine; the run id then defaults to one derived from the configuration, the same on every host)");
  return {launch, [a] { return tandem::app::launch(*a, self_exe_path()); }};
}

}  // namespace tandem::app
