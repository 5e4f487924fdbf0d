// `tandem run`: host the components of one deployment process in this process.
#include <iostream>
#include <memory>

#include "run_host.hpp"
#include "run_options.hpp"
#include "verb.hpp"
#include "view_child.hpp"

namespace tandem::app {

Verb add_run_verb(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  auto* run = app.add_subcommand("run", "host the components of one deployment process in this process");
  add_run_options(*run, *a);
  add_run_process_options(*run, *a);
  auto view = std::make_shared<std::optional<std::string>>();
  run->add_option("--view", *view, "serve the run live to Foxglove and the live page (tandem view) on 127.0.0.1:PORT "
                                   "(default 8765); never holds up the run")
      ->expected(0, 1);
  return {run, [a, view] {
            if (a->deploy_path.empty()) {
              try {
                a->deploy_path = default_data_file("deploy/single-process.json");
              } catch (const std::exception& e) {
                std::cerr << "run: error: " << e.what() << " (--deploy)\n";
                return 1;
              }
            }
            std::unique_ptr<ViewChild> viewer;
            if (*view) {
              try {
                viewer = std::make_unique<ViewChild>(*a, (*view)->empty() ? std::string("8765") : **view);
              } catch (const std::exception& e) {
                std::cerr << "run: error: " << e.what() << "\n";
                return 1;
              }
            }
            return run_here(*a);
          }};
}

}  // namespace tandem::app
