// `tandem report RUN.mcap -o DIR`: the paper's figures, metrics.json and REPRODUCTION.md from
// a recording. The work is done by the project's Node program components/report (the official
// MCAP readers and a plotting library are npm packages); this verb only finds it (in the data
// directory, data_dir.hpp; TANDEM_REPORT_DIR replaces it) and runs it.
// The report reads the recording alone: it never links or runs the simulation.
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <cerrno>
#include <cstring>
#include <memory>

#include "verb.hpp"

namespace tandem::app {

namespace fs = std::filesystem;

namespace {

int run_report(const std::vector<std::string>& args) {
  const char* env = std::getenv("TANDEM_REPORT_DIR");
  fs::path dir;
  try {
    dir = env ? fs::path(env) : data_dir().report;
  } catch (const std::exception& e) {
    std::cerr << "report: error: " << e.what() << "\n";
    return 1;
  }
  const fs::path main = dir / "src" / "main.mjs";
  if (!fs::is_regular_file(main)) {
    std::cerr << "report: error: no report program at " << main.string() << "\n";
    return 1;
  }
  if (!fs::is_directory(dir / "node_modules")) {
    std::cerr << "report: error: " << (dir / "node_modules").string() << " is missing: run 'npm ci' in "
              << dir.string() << " (deploy/build.sh does)\n";
    return 1;
  }
  std::vector<std::string> argv = {"node", main.string()};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> cargv;
  for (auto& s : argv) cargv.push_back(s.data());
  cargv.push_back(nullptr);
  std::cout.flush();
  execvp("node", cargv.data());
  std::cerr << "report: error: cannot run node (Node.js 18 or newer is needed): " << std::strerror(errno) << "\n";
  return 1;
}

}  // namespace

Verb add_report_verb(CLI::App& app) {
  struct State {
    std::string recording, out, at, campaign, summary, kinematic, reproduction;
    bool png = true;
  };
  auto s = std::make_shared<State>();
  auto* cmd = app.add_subcommand("report", "the paper's figures (HTML page, PNGs), metrics.json and REPRODUCTION.md "
                                           "from a recording (run.mcap)");
  cmd->add_option("recording", s->recording, "the recording (runs/<name>/run.mcap)")->required();
  cmd->add_option("-o,--out", s->out, "output directory (index.html, fig7..10.png, metrics.json, REPRODUCTION.md)")
      ->required();
  cmd->add_option("--at", s->at, "Fig. 7's instants, comma-separated seconds (default: the paper's 0,40,60,100,122.5,160,240)");
  cmd->add_option("--campaign", s->campaign, "a campaign's campaign.json (tandem campaign) whose knee goes into the "
                                             "reproduction table and whose plot goes into the page");
  cmd->add_option("--summary", s->summary, "the run's summary.json: every figure it shares with the report must agree "
                                           "(else exit 4); its final digest goes into REPRODUCTION.md's header");
  cmd->add_option("--kinematic", s->kinematic, "summary.json of the same scenario flown by the kinematic vehicles "
                                               "(the wind recovery's yardstick in the reproduction table)");
  cmd->add_option("--reproduction", s->reproduction, "also write REPRODUCTION.md here (docs/REPRODUCTION.md)");
  cmd->add_flag("!--no-png", s->png, "no PNGs (they need Chromium)");
  return {cmd, [s] {
            std::vector<std::string> a = {s->recording, "-o", s->out};
            if (!s->at.empty()) a.insert(a.end(), {"--at", s->at});
            std::string cmdline = "tandem report " + s->recording + " -o " + s->out;
            for (const auto& [flag, value] : {std::pair<const char*, const std::string&>{"--campaign", s->campaign},
                                              {"--summary", s->summary},
                                              {"--kinematic", s->kinematic},
                                              {"--reproduction", s->reproduction}}) {
              if (value.empty()) continue;
              a.insert(a.end(), {flag, value});
              cmdline += std::string(" ") + flag + " " + value;
            }
            if (!s->png) a.push_back("--no-png");
            a.insert(a.end(), {"--command", cmdline});
            return run_report(a);
          }};
}

}  // namespace tandem::app
