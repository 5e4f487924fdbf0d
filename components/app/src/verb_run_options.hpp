// The options `tandem run` and `tandem launch` share (defined in verb_run.cpp).
#pragma once
#include <CLI/CLI.hpp>
#include <string>

#include "run_host.hpp"

namespace tandem::app {

void add_run_options(CLI::App& cmd, RunArgs& a, std::string& mode);

}  // namespace tandem::app
