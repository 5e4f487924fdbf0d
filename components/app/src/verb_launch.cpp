// `tandem launch DEPLOY`: start every process of a deployment and supervise them.
#include <iostream>
#include <memory>

#include "run_host.hpp"
#include "run_options.hpp"
#include "verb.hpp"
#include "view_child.hpp"

namespace tandem::app {

Verb add_launch_verb(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  auto* launch = app.add_subcommand("launch", "start every process of a deployment, supervise them, stop all if one fails");
  launch->add_option("deploy", a->deploy_path, "deployment file (deploy/*.json)")->required()->check(CLI::ExistingFile);
  add_run_options(*launch, *a);
  launch->add_option("--host", a->host,
                     "start only the processes of this host of the deployment's network block (one command per "
                     "machine; the run id then defaults to one derived from the configuration, the same on every host)");
  auto view = std::make_shared<std::optional<std::string>>();
  launch->add_option("--view", *view, "serve the run live to Foxglove and the live page (tandem view) on 127.0.0.1:PORT "
                                      "(default 8765); never holds up the run")
      ->expected(0, 1);
  return {launch, [a, view] {
            std::unique_ptr<ViewChild> viewer;
            if (*view) {
              try {
                viewer = std::make_unique<ViewChild>(*a, (*view)->empty() ? std::string("8765") : **view);
              } catch (const std::exception& e) {
                std::cerr << "launch: error: " << e.what() << "\n";
                return 1;
              }
            }
            return tandem::app::launch(*a, self_exe_path());
          }};
}

}  // namespace tandem::app
