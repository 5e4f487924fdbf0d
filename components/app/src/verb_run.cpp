// `tandem run`: host the components of one deployment process in this process.
#include <memory>

#include "run_host.hpp"
#include "run_options.hpp"
#include "verb.hpp"

namespace tandem::app {

Verb add_run_verb(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  auto* run = app.add_subcommand("run", "host the components of one deployment process in this process");
  a->deploy_path = "deploy/single-process.json";
  add_run_options(*run, *a);
  add_run_process_options(*run, *a);
  return {run, [a] { return run_here(*a); }};
}

}  // namespace tandem::app
