// `tandem campaign FILE`: runs a campaign's plan (scenarios/wind-sweep.json), `workers` runs at
// a time, each an isolated `tandem run` child process (the local transport, or a DDS domain of
// its own), and writes runs/<campaign>/campaign.{md,json,svg}. One progress line for the
// whole campaign (runs done, failed, running, ETA); a failed run is reported and the others go on.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <thread>

#include "child_process.hpp"
#include "run_host.hpp"
#include "tandem/common/json_reader.hpp"
#include "tandem/scenario/campaign.hpp"
#include "tandem/scenario/scenario.hpp"
#include "verb.hpp"

namespace tandem::app {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using scenario::Campaign;
using scenario::CampaignResult;
using scenario::CampaignRun;

namespace {

volatile sig_atomic_t g_campaign_stop = 0;
void on_campaign_stop(int sig) { g_campaign_stop = sig; }

std::string last_line(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  return last.size() > 200 ? last.substr(0, 200) + "..." : last;
}

/// Reads the run's summary.json into the result (the figures the campaign compares).
void read_summary(const fs::path& dir, CampaignResult& r) {
  const nlohmann::json s = config::read_json_file((dir / "summary.json").string());
  if (s.value("exit", std::string()) != "done") throw std::runtime_error("summary says " + s.value("exit", std::string("?")));
  const auto& rms = s.at("payload_tracking_rms_m").at("after_20_s");
  if (rms.is_null() || rms.at("x").is_null())
    throw std::runtime_error("summary.json has no payload tracking RMS after 20 s (a run must last longer than 20 s)");
  r.rms_x_m = rms.at("x").get<double>();
  r.rms_y_m = rms.at("y").get<double>();
  r.rms_z_m = rms.at("z").get<double>();
  r.rms_m = std::sqrt(r.rms_x_m * r.rms_x_m + r.rms_y_m * r.rms_y_m + r.rms_z_m * r.rms_z_m);
  const auto& d = s.at("distance_d_m").at("after_20_s");
  if (!d.is_null()) {
    r.d_min_m = d.at("min").get<double>();
    r.d_max_m = d.at("max").get<double>();
  }
  r.ok = true;
}

struct Active {
  CampaignRun run;
  pid_t pid = -1;
  Clock::time_point start;
  bool timed_out = false;
};

int run_campaign(const std::string& file, const std::string& runs_dir, std::optional<uint32_t> workers_override,
                 bool progress, bool tabulate_only) {
  Campaign c;
  nlohmann::json base;
  try {
    c = scenario::load_campaign(file);
    if (workers_override) c.workers = *workers_override;
    base = scenario::load_scenario(c.scenario_path, c.overrides, c.duration_s).effective;
  } catch (const std::exception& e) {
    std::cerr << "campaign: error: " << e.what() << "\n";
    return 1;
  }
  const auto plan = scenario::campaign_plan(c);
  const fs::path out = fs::path(runs_dir) / c.name;
  // Check every run's configuration before starting any: a bad value must not leave half a campaign.
  std::vector<fs::path> configs;
  try {
    fs::create_directories(out);
    for (const auto& r : plan) {
      if (tabulate_only) break;
      const nlohmann::json e = scenario::campaign_run_config(c, base, r);
      scenario::parse_scenario(e, (out / r.name / "scenario.json").string());
      fs::create_directories(out / r.name);
      configs.push_back(out / r.name / "scenario.json");
      std::ofstream(configs.back()) << e.dump(2) << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "campaign: error: " << e.what() << "\n";
    return 1;
  }

  struct sigaction sa {};
  sa.sa_handler = on_campaign_stop;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  const std::string self = self_exe_path();
  const bool tty = isatty(STDERR_FILENO) != 0;
  std::vector<CampaignResult> results(plan.size());
  std::vector<Active> active;
  std::size_t next = 0, done = 0, failed = 0;
  const auto t0 = Clock::now();
  auto last_print = t0 - std::chrono::hours(1);
  double run_wall_sum = 0;
  const auto show = [&](bool force) {
    if (!progress) return;
    const auto now = Clock::now();
    if (!force && now - last_print < std::chrono::seconds(tty ? 1 : 15)) return;
    last_print = now;
    const double el = std::chrono::duration<double>(now - t0).count();
    std::string eta = "?";
    if (done > 0) {
      // Remaining runs at the mean wall time per run, spread over the workers.
      const double per_run = run_wall_sum / static_cast<double>(done);
      const double left = per_run * static_cast<double>(plan.size() - done) / c.workers;
      char b[32];
      std::snprintf(b, sizeof b, "%.0f s", left);
      eta = b;
    }
    char line[256];
    std::snprintf(line, sizeof line, "campaign %s: %zu/%zu runs done, %zu failed, %zu running, %.0f s elapsed, ETA %s",
                  c.name.c_str(), done, plan.size(), failed, active.size(), el, eta.c_str());
    if (tty)
      std::fprintf(stderr, "\r%s   ", line);
    else
      std::fprintf(stderr, "%s\n", line);
    std::fflush(stderr);
  };

  if (tabulate_only) {
    // The runs are there already (an earlier campaign): read their summaries again.
    for (const auto& r : plan) {
      CampaignResult& res = results[r.index];
      res.run = r;
      try {
        read_summary(out / r.name, res);
      } catch (const std::exception& e) {
        res.failure = std::string("no usable summary: ") + e.what();
        ++failed;
      }
    }
    next = plan.size();
  }
  bool show_now = false;
  while ((next < plan.size() || !active.empty())) {
    while (!g_campaign_stop && next < plan.size() && active.size() < c.workers) {
      const CampaignRun& r = plan[next];
      std::vector<std::string> argv = {self, "run", "--scenario", configs[next].string(), "--deploy", c.deploy_path,
                                       "--dds", c.dds, "--runs-dir", out.string(), "--name", r.name,
                                       "--no-progress", "--no-digests"};
      if (c.dds != "local") argv.insert(argv.end(), {"--domain", std::to_string(c.domain_base + r.index)});
      const pid_t pid = spawn_child(argv, (out / r.name / "run.log").string(), "campaign");
      if (pid < 0) {
        std::cerr << "campaign: fork failed\n";
        return 1;
      }
      active.push_back({r, pid, Clock::now()});
      ++next;
    }
    if (show_now) {
      show(true);
      show_now = false;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid > 0) {
      for (auto it = active.begin(); it != active.end(); ++it) {
        if (it->pid != pid) continue;
        CampaignResult& res = results[it->run.index];
        res.run = it->run;
        res.wall_s = std::chrono::duration<double>(Clock::now() - it->start).count();
        const fs::path dir = out / it->run.name;
        if (it->timed_out) {
          res.failure = "killed after the run timeout of " + std::to_string(static_cast<int>(c.run_timeout_s)) + " s";
        } else if (!(WIFEXITED(status) && WEXITSTATUS(status) == 0)) {
          res.failure = describe_exit(status) + ": " + last_line(dir / "run.log");
        } else {
          try {
            read_summary(dir, res);
          } catch (const std::exception& e) {
            res.failure = std::string("unreadable summary: ") + e.what();
          }
        }
        ++done;
        run_wall_sum += res.wall_s;
        if (!res.ok) {
          ++failed;
          if (tty && progress) std::fprintf(stderr, "\n");
          std::fprintf(stderr, "campaign %s: run %s failed: %s (log: %s)\n", c.name.c_str(), res.run.name.c_str(),
                       res.failure.c_str(), (dir / "run.log").c_str());
        }
        active.erase(it);
        show_now = true;  // after the next run has started, so "running" counts it
        break;
      }
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    for (auto& a : active) {
      const double el = std::chrono::duration<double>(Clock::now() - a.start).count();
      if ((el > c.run_timeout_s || g_campaign_stop) && !a.timed_out) {
        a.timed_out = true;
        kill(a.pid, SIGKILL);
      }
    }
    show(false);
  }
  if (show_now) show(true);
  if (tty && progress) std::fprintf(stderr, "\n");
  // Runs never started (interrupted) are failures too, so the table always has every row.
  for (std::size_t i = 0; i < plan.size(); ++i) {
    if (results[i].run.name.empty()) {
      results[i].run = plan[i];
      results[i].failure = "not run (campaign interrupted)";
    }
  }
  std::vector<scenario::Knee> knees;
  for (std::size_t s = 0; s < c.series.size(); ++s) {
    std::vector<CampaignResult> rs;
    for (const auto& r : results)
      if (r.run.series == s) rs.push_back(r);
    knees.push_back(scenario::find_knee(rs, c.knee_factor));
  }
  const std::string md = scenario::campaign_markdown(c, results, knees);
  std::ofstream(out / "campaign.md") << md;
  std::ofstream(out / "campaign.svg") << scenario::campaign_svg(c, results, knees);
  std::ofstream(out / "campaign.json") << scenario::campaign_json(c, results, knees).dump(2) << "\n";
  std::cout << md << "\nwrote " << (out / "campaign.md").string() << ", campaign.svg, campaign.json\n";
  if (g_campaign_stop) return 2;
  return failed == plan.size() ? 2 : 0;
}

}  // namespace

Verb add_campaign_verb(CLI::App& app) {
  struct State {
    std::string file;
    std::string runs_dir = "runs";
    std::optional<uint32_t> workers;
    bool progress = true;
    bool tabulate_only = false;
  };
  auto s = std::make_shared<State>();
  auto* cmd = app.add_subcommand("campaign", "run many variants of a scenario (scenarios/wind-sweep.json) in parallel and "
                                             "tabulate and plot what they measured");
  cmd->add_option("file", s->file, "campaign file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--runs-dir", s->runs_dir, "where outputs go (runs/<campaign>/)");
  cmd->add_option("--workers", s->workers, "runs at once (default: the campaign's)")->check(CLI::Range(1, 64));
  cmd->add_flag("!--no-progress", s->progress, "do not show progress");
  cmd->add_flag("--tabulate-only", s->tabulate_only, "run nothing: tabulate and plot the runs an earlier campaign left "
                                                     "in runs/<campaign>/");
  return {cmd, [s] { return run_campaign(s->file, s->runs_dir, s->workers, s->progress, s->tabulate_only); }};
}

}  // namespace tandem::app
