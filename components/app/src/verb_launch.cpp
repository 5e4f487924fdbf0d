// `tandem launch DEPLOY`: start every process of a deployment and supervise them.
#include <memory>

#include "run_host.hpp"
#include "verb.hpp"
#include "verb_run_options.hpp"

namespace tandem::app {

Verb add_launch_verb(CLI::App& app) {
  struct State {
    RunArgs args;
    std::string mode = "lockstep";
  };
  auto s = std::make_shared<State>();
  auto* launch = app.add_subcommand("launch", "start every process of a deployment, supervise them, stop all if one fails");
  launch->add_option("deploy", s->args.deploy_path, "deployment file (deploy/*.json)")->required()->check(CLI::ExistingFile);
  add_run_options(*launch, s->args, s->mode);
  launch->add_option("--host", s->args.host,
                     "start only the processes of this host of the deployment's network block (one command per "
                     "machine; the run id then defaults to one derived from the configuration, the same on every host)");
  return {launch, [s] {
            s->args.mode = *transport::parse_run_mode(s->mode);
            return tandem::app::launch(s->args, self_exe_path());
          }};
}

}  // namespace tandem::app
