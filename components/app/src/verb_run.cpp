// `tandem run`: host the components of one deployment process in this process.
#include <iostream>
#include <memory>

#include "run_host.hpp"
#include "run_options.hpp"
#include "verb.hpp"

namespace tandem::app {

Verb add_run_verb(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  auto* run = app.add_subcommand("run", "host the components of one deployment process in this process");
  add_run_options(*run, *a);
  add_run_process_options(*run, *a);
  return {run, [a] {
            if (a->deploy_path.empty()) {
              try {
                a->deploy_path = default_data_file("deploy/single-process.json");
              } catch (const std::exception& e) {
                std::cerr << "run: error: " << e.what() << " (--deploy)\n";
                return 1;
              }
            }
            return run_here(*a);
          }};
}

}  // namespace tandem::app
