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
#include "run_options.hpp"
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

/// One campaign from its checked run configurations to its table: starts the runs `workers` at
/// a time, reaps them, kills those past the run timeout, and shows one progress line.
class CampaignRunner {
 public:
  CampaignRunner(Campaign c, std::vector<CampaignRun> plan, fs::path out, std::vector<fs::path> configs, bool progress)
      : c_(std::move(c)), plan_(std::move(plan)), out_(std::move(out)), configs_(std::move(configs)),
        progress_(progress), tty_(isatty(STDERR_FILENO) != 0), results_(plan_.size()) {}

  /// The runs are there already (an earlier campaign): read their summaries again.
  void tabulate_existing() {
    for (const auto& r : plan_) {
      CampaignResult& res = results_[r.index];
      res.run = r;
      try {
        read_summary(out_ / r.name, res);
      } catch (const std::exception& e) {
        res.failure = std::string("no usable summary: ") + e.what();
        ++failed_;
      }
    }
    next_ = plan_.size();
  }

  /// Runs every run not yet run; false when a child could not be started.
  bool run_all() {
    bool show_now = false;
    while (next_ < plan_.size() || !active_.empty()) {
      while (!g_campaign_stop && next_ < plan_.size() && active_.size() < c_.workers)
        if (!start(plan_[next_++])) return false;
      if (show_now) {
        show(true);
        show_now = false;
      }
      int status = 0;
      const pid_t pid = waitpid(-1, &status, WNOHANG);
      if (pid > 0) {
        // Shown after the next run has started, so "running" counts it.
        show_now = reap(pid, status);
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
      kill_overdue();
      show(false);
    }
    if (show_now) show(true);
    if (tty_ && progress_) std::fprintf(stderr, "\n");
    return true;
  }

  /// Writes campaign.{md,svg,json}; returns the exit code (2 when interrupted or every run failed).
  int write_outputs() {
    // Runs never started (interrupted) are failures too, so the table always has every row.
    for (std::size_t i = 0; i < plan_.size(); ++i) {
      if (results_[i].run.name.empty()) {
        results_[i].run = plan_[i];
        results_[i].failure = "not run (campaign interrupted)";
      }
    }
    std::vector<scenario::Knee> knees;
    for (std::size_t s = 0; s < c_.series.size(); ++s) {
      std::vector<CampaignResult> rs;
      for (const auto& r : results_)
        if (r.run.series == s) rs.push_back(r);
      knees.push_back(scenario::find_knee(rs, c_.knee_factor));
    }
    const std::string md = scenario::campaign_markdown(c_, results_, knees);
    std::ofstream(out_ / "campaign.md") << md;
    std::ofstream(out_ / "campaign.svg") << scenario::campaign_svg(c_, results_, knees);
    std::ofstream(out_ / "campaign.json") << scenario::campaign_json(c_, results_, knees).dump(2) << "\n";
    std::cout << md << "\nwrote " << (out_ / "campaign.md").string() << ", campaign.svg, campaign.json\n";
    if (g_campaign_stop) return 2;
    return failed_ == plan_.size() ? 2 : 0;
  }

 private:
  /// One isolated `tandem run`: the local transport, or a DDS domain of its own.
  bool start(const CampaignRun& r) {
    RunArgs a;
    a.scenario_path = configs_[r.index].string();
    a.deploy_path = c_.deploy_path;
    a.dds = c_.dds;
    if (c_.dds != "local") a.domain = c_.domain_base + r.index;
    a.runs_dir = out_.string();
    a.name = r.name;
    a.progress = false;
    a.digests = false;
    std::vector<std::string> argv = {self_, "run"};
    for (auto& arg : run_argv(a)) argv.push_back(std::move(arg));
    const pid_t pid = spawn_child(argv, (out_ / r.name / "run.log").string(), "campaign");
    if (pid < 0) {
      std::cerr << "campaign: fork failed\n";
      return false;
    }
    active_.push_back({r, pid, Clock::now()});
    return true;
  }

  /// Files the result of the child `pid` if it is one of the campaign's; true if it was.
  bool reap(pid_t pid, int status) {
    for (auto it = active_.begin(); it != active_.end(); ++it) {
      if (it->pid != pid) continue;
      CampaignResult& res = results_[it->run.index];
      res.run = it->run;
      res.wall_s = std::chrono::duration<double>(Clock::now() - it->start).count();
      const fs::path dir = out_ / it->run.name;
      if (it->timed_out) {
        res.failure = "killed after the run timeout of " + std::to_string(static_cast<int>(c_.run_timeout_s)) + " s";
      } else if (!(WIFEXITED(status) && WEXITSTATUS(status) == 0)) {
        res.failure = describe_exit(status) + ": " + last_line(dir / "run.log");
      } else {
        try {
          read_summary(dir, res);
        } catch (const std::exception& e) {
          res.failure = std::string("unreadable summary: ") + e.what();
        }
      }
      ++done_;
      run_wall_sum_ += res.wall_s;
      if (!res.ok) {
        ++failed_;
        if (tty_ && progress_) std::fprintf(stderr, "\n");
        std::fprintf(stderr, "campaign %s: run %s failed: %s (log: %s)\n", c_.name.c_str(), res.run.name.c_str(),
                     res.failure.c_str(), (dir / "run.log").c_str());
      }
      active_.erase(it);
      return true;
    }
    return false;
  }

  void kill_overdue() {
    for (auto& a : active_) {
      const double el = std::chrono::duration<double>(Clock::now() - a.start).count();
      if ((el > c_.run_timeout_s || g_campaign_stop) && !a.timed_out) {
        a.timed_out = true;
        kill(a.pid, SIGKILL);
      }
    }
  }

  void show(bool force) {
    if (!progress_) return;
    const auto now = Clock::now();
    if (!force && now - last_print_ < std::chrono::seconds(tty_ ? 1 : 15)) return;
    last_print_ = now;
    const double el = std::chrono::duration<double>(now - t0_).count();
    std::string eta = "?";
    if (done_ > 0) {
      // Remaining runs at the mean wall time per run, spread over the workers.
      const double per_run = run_wall_sum_ / static_cast<double>(done_);
      const double left = per_run * static_cast<double>(plan_.size() - done_) / c_.workers;
      char b[32];
      std::snprintf(b, sizeof b, "%.0f s", left);
      eta = b;
    }
    char line[256];
    std::snprintf(line, sizeof line, "campaign %s: %zu/%zu runs done, %zu failed, %zu running, %.0f s elapsed, ETA %s",
                  c_.name.c_str(), done_, plan_.size(), failed_, active_.size(), el, eta.c_str());
    if (tty_)
      std::fprintf(stderr, "\r%s   ", line);
    else
      std::fprintf(stderr, "%s\n", line);
    std::fflush(stderr);
  }

  const Campaign c_;
  const std::vector<CampaignRun> plan_;
  const fs::path out_;
  const std::vector<fs::path> configs_;
  const bool progress_, tty_;
  const std::string self_ = self_exe_path();
  std::vector<CampaignResult> results_;
  std::vector<Active> active_;
  std::size_t next_ = 0, done_ = 0, failed_ = 0;
  const Clock::time_point t0_ = Clock::now();
  Clock::time_point last_print_ = t0_ - std::chrono::hours(1);
  double run_wall_sum_ = 0;
};

/// Writes every run's scenario.json, checked, before any run starts: a bad value must not
/// leave half a campaign.
std::vector<fs::path> write_run_configs(const Campaign& c, const nlohmann::json& base,
                                        const std::vector<CampaignRun>& plan, const fs::path& out) {
  std::vector<fs::path> configs;
  fs::create_directories(out);
  for (const auto& r : plan) {
    const nlohmann::json e = scenario::campaign_run_config(c, base, r);
    scenario::parse_scenario(e, (out / r.name / "scenario.json").string());
    fs::create_directories(out / r.name);
    configs.push_back(out / r.name / "scenario.json");
    std::ofstream(configs.back()) << e.dump(2) << "\n";
  }
  return configs;
}

int run_campaign(const std::string& file, const std::string& runs_dir, std::optional<uint32_t> workers_override,
                 bool progress, bool tabulate_only) {
  Campaign c;
  std::vector<CampaignRun> plan;
  fs::path out;
  std::vector<fs::path> configs;
  try {
    c = scenario::load_campaign(file);
    if (workers_override) c.workers = *workers_override;
    const nlohmann::json base = scenario::load_scenario(c.scenario_path, c.overrides, c.duration_s).effective;
    plan = scenario::campaign_plan(c);
    out = fs::path(runs_dir) / c.name;
    if (tabulate_only) fs::create_directories(out);
    else configs = write_run_configs(c, base, plan, out);
  } catch (const std::exception& e) {
    std::cerr << "campaign: error: " << e.what() << "\n";
    return 1;
  }
  struct sigaction sa {};
  sa.sa_handler = on_campaign_stop;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  CampaignRunner runner(std::move(c), std::move(plan), out, std::move(configs), progress);
  if (tabulate_only) runner.tabulate_existing();
  if (!runner.run_all()) return 1;
  return runner.write_outputs();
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
