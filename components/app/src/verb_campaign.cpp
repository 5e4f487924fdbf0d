// `tandem campaign FILE`: runs a campaign's points (docs/campaigns.md) with an engine and
// aggregates them into DIR/campaign.{json,md,svg}:
//  - `--executor local` (default): `workers` points at a time, each a `tandem campaign
//    run-point` child on this machine (its output in the point's run.log); resumable (points
//    with a completed result are skipped); one progress line (k of N done, ETA);
//  - `--executor slurm`: a job array whose tasks run `tandem campaign run-point` on the
//    cluster, and a collect job after it (campaign_slurm.cpp).
// `tandem campaign run-point FILE INDEX` runs one point; `tandem campaign collect DIR`
// aggregates whatever points have results. Every engine writes the same point.json per point,
// and the outputs come from those alone.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <thread>

#include "campaign_dir.hpp"
#include "child_process.hpp"
#include "run_host.hpp"
#include "verb.hpp"

namespace tandem::app {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using scenario::Campaign;
using scenario::CampaignPoint;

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

/// The run-point command line of a point (both engines run points with it).
std::vector<std::string> run_point_argv(const std::string& self, const CampaignInput& in, const fs::path& out,
                                        std::size_t index) {
  std::vector<std::string> v = {self, "campaign", "run-point", in.file, std::to_string(index), "--out", out.string()};
  if (in.overrides.samples) v.insert(v.end(), {"--samples", std::to_string(*in.overrides.samples)});
  if (in.overrides.duration_s) {
    char b[64];
    std::snprintf(b, sizeof b, "%.17g", *in.overrides.duration_s);
    v.insert(v.end(), {"--duration-s", b});
  }
  return v;
}

struct Active {
  CampaignPoint point;
  pid_t pid = -1;
  Clock::time_point start;
  bool killed = false;
};

/// The local engine: `workers` run-point children at a time, the overdue killed, one progress line.
class LocalEngine {
 public:
  LocalEngine(const LoadedCampaign& lc, fs::path out, std::vector<CampaignPoint> todo, std::size_t total, bool progress)
      : lc_(lc), c_(lc.campaign), out_(std::move(out)), todo_(std::move(todo)), total_(total), progress_(progress),
        tty_(isatty(STDERR_FILENO) != 0) {}

  void run() {
    bool show_now = false;
    while ((next_ < todo_.size() && !g_campaign_stop) || !active_.empty()) {
      while (!g_campaign_stop && next_ < todo_.size() && active_.size() < c_.workers)
        if (!start(todo_[next_++])) g_campaign_stop = SIGTERM;
      if (show_now) show(true), show_now = false;
      int status = 0;
      const pid_t pid = waitpid(-1, &status, WNOHANG);
      if (pid > 0) show_now = reap(pid, status);
      else std::this_thread::sleep_for(std::chrono::milliseconds(100));
      kill_overdue();
      show(false);
    }
    if (show_now) show(true);
    if (tty_ && progress_) std::fprintf(stderr, "\n");
  }

 private:
  bool start(const CampaignPoint& p) {
    const fs::path dir = point_dir(out_, p);
    const pid_t pid = spawn_child(run_point_argv(self_, lc_.input, out_, p.index), (dir / "run.log").string(), "campaign");
    if (pid < 0) {
      std::cerr << "campaign: fork failed\n";
      return false;
    }
    active_.push_back({p, pid, Clock::now()});
    return true;
  }

  bool reap(pid_t pid, int status) {
    for (auto it = active_.begin(); it != active_.end(); ++it) {
      if (it->pid != pid) continue;
      const double wall = std::chrono::duration<double>(Clock::now() - it->start).count();
      const fs::path dir = point_dir(out_, it->point);
      auto r = read_point_result(c_, out_, it->point);
      if (it->killed || !r) {
        // The child could not write its result: the engine records why.
        const std::string why = it->killed ? (g_campaign_stop ? std::string("killed (campaign interrupted)")
                                                               : "killed after the run timeout of " +
                                                                     std::to_string(static_cast<int>(c_.run_timeout_s)) + " s")
                                           : describe_exit(status) + ": " + last_line(dir / "run.log");
        r = scenario::point_result_failed(it->point, why);
        try {
          write_point_result(c_, out_, *r);
        } catch (const std::exception& e) {
          std::cerr << "campaign: " << e.what() << "\n";
        }
      }
      ++done_;
      wall_sum_ += wall;
      if (!r->completed) {
        ++failed_;
        if (tty_ && progress_) std::fprintf(stderr, "\n");
        std::fprintf(stderr, "campaign %s: point %zu (%s) failed: %s (log: %s)\n", c_.name.c_str(), it->point.index,
                     it->point.name.c_str(), r->failure.c_str(), (dir / "run.log").c_str());
      }
      active_.erase(it);
      return true;
    }
    return false;
  }

  void kill_overdue() {
    for (auto& a : active_) {
      const double el = std::chrono::duration<double>(Clock::now() - a.start).count();
      if ((el > c_.run_timeout_s || g_campaign_stop) && !a.killed) {
        a.killed = true;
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
      // The points left at the mean wall time per point so far, spread over the workers.
      const double left = wall_sum_ / static_cast<double>(done_) * static_cast<double>(todo_.size() - done_) / c_.workers;
      char b[32];
      std::snprintf(b, sizeof b, "%.0f s", left);
      eta = b;
    }
    const std::size_t skipped = total_ - todo_.size();
    char line[320];
    std::snprintf(line, sizeof line, "campaign %s: %zu of %zu done%s, %zu failed, %zu running, %.0f s elapsed, ETA %s",
                  c_.name.c_str(), skipped + done_, total_,
                  skipped ? (" (" + std::to_string(skipped) + " from before)").c_str() : "", failed_, active_.size(), el,
                  eta.c_str());
    if (tty_) std::fprintf(stderr, "\r%s   ", line);
    else std::fprintf(stderr, "%s\n", line);
    std::fflush(stderr);
  }

  const LoadedCampaign& lc_;
  const Campaign& c_;
  const fs::path out_;
  const std::vector<CampaignPoint> todo_;
  const std::size_t total_;
  const bool progress_, tty_;
  const std::string self_ = self_exe_path();
  std::vector<Active> active_;
  std::size_t next_ = 0, done_ = 0, failed_ = 0;
  const Clock::time_point t0_ = Clock::now();
  Clock::time_point last_print_ = t0_ - std::chrono::hours(1);
  double wall_sum_ = 0;
};

struct CampaignArgs {
  std::string file;
  std::string executor = "local";
  std::optional<std::string> out;
  std::optional<std::size_t> samples;
  std::optional<double> duration_s;
  std::optional<uint32_t> workers;
  bool progress = true;
  SlurmOptions slurm;
};

CampaignInput input_of(const std::string& file, std::optional<std::size_t> samples, std::optional<double> duration_s) {
  CampaignInput in;
  in.file = fs::absolute(file).lexically_normal().string();
  in.shown = file;
  in.overrides.samples = samples;
  in.overrides.duration_s = duration_s;
  return in;
}

int run_campaign(const CampaignArgs& a) {
  LoadedCampaign lc;
  fs::path out;
  try {
    lc = load_campaign_input(input_of(a.file, a.samples, a.duration_s));
    if (a.workers) lc.campaign.workers = *a.workers;
    out = a.out ? fs::path(*a.out) : fs::path("runs") / lc.campaign.name;
    // Every point's configuration is checked before any run starts.
    bind_campaign_dir(out, lc.input);
    write_point_configs(lc, out);
  } catch (const std::exception& e) {
    std::cerr << "campaign: error: " << e.what() << "\n";
    return 1;
  }
  if (a.executor == "slurm") return submit_campaign_to_slurm(lc, out, a.slurm);
  if (a.slurm.dry_run || a.slurm.resubmit_failed) {
    std::cerr << "campaign: error: --dry-run and --resubmit-failed are for --executor slurm (the local engine always "
                 "reruns the points without a completed result)\n";
    return 1;
  }
  std::vector<CampaignPoint> todo;
  const auto points = scenario::campaign_points(lc.campaign);
  for (const auto& p : points) {
    const auto r = read_point_result(lc.campaign, out, p);
    if (!r || !r->completed) todo.push_back(p);
  }
  struct sigaction sa {};
  sa.sa_handler = on_campaign_stop;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  LocalEngine engine(lc, out, std::move(todo), points.size(), a.progress);
  engine.run();
  const int rc = collect_campaign(out, true);
  if (g_campaign_stop) return 2;
  return rc;
}

}  // namespace

Verb add_campaign_verb(CLI::App& app) {
  auto a = std::make_shared<CampaignArgs>();
  auto* cmd = app.add_subcommand("campaign", "run a campaign (grids and seeded samples of scenario parameters; "
                                             "docs/campaigns.md) locally or on Slurm, and aggregate what it measured");
  cmd->add_option("file", a->file, "campaign file (scenarios/wind-sweep.json)");
  cmd->add_option("--executor", a->executor, "local (default): on this machine; slurm: as a job array")
      ->check(CLI::IsMember({"local", "slurm"}));
  cmd->add_option("--out", a->out, "results directory (default runs/<campaign>/)");
  cmd->add_option("--samples", a->samples, "points per grid cell (replaces the file's)")->check(CLI::Range(1, 10'000'000));
  cmd->add_option("--duration-s", a->duration_s, "duration of every run (replaces the file's)")->check(CLI::PositiveNumber);
  cmd->add_option("--workers", a->workers, "local: points at once (default: the campaign's)")->check(CLI::Range(1, 64));
  cmd->add_flag("!--no-progress", a->progress, "do not show progress");
  cmd->add_option("--partition", a->slurm.partition, "slurm: partition");
  cmd->add_option("--time", a->slurm.time, "slurm: time limit of a task (sbatch --time)");
  cmd->add_option("--cpus-per-task", a->slurm.cpus_per_task, "slurm: CPUs per task (default 1)")->check(CLI::Range(1, 1024));
  cmd->add_option("--array-max", a->slurm.array_max, "slurm: at most this many tasks at once (--array=...%MAX)")
      ->check(CLI::Range(1, 1'000'000));
  cmd->add_option("--max-array-size", a->slurm.max_array_size,
                  "slurm: the cluster's array size limit (default: MaxArraySize from scontrol, else 1001)")
      ->check(CLI::Range(1, 4'000'000));
  cmd->add_option("--sbatch-arg", a->slurm.sbatch_args, "slurm: one more sbatch option (repeatable), e.g. --sbatch-arg=--qos=low");
  cmd->add_flag("--dry-run", a->slurm.dry_run, "slurm: write the job scripts and print the sbatch commands, submit nothing");
  cmd->add_flag("--resubmit-failed", a->slurm.resubmit_failed,
                "slurm: submit again only the points of an earlier submission without a completed result");

  struct PointArgs {
    std::string file, out;
    std::size_t index = 0;
    std::optional<std::size_t> samples;
    std::optional<double> duration_s;
  };
  auto pa = std::make_shared<PointArgs>();
  auto* point = cmd->add_subcommand("run-point", "run one point of a campaign here (what both engines run) and write "
                                                 "its point.json");
  point->add_option("file", pa->file, "campaign file")->required()->check(CLI::ExistingFile);
  point->add_option("index", pa->index, "point index (0 .. N-1)")->required();
  point->add_option("--out", pa->out, "results directory (default runs/<campaign>/)");
  point->add_option("--samples", pa->samples, "as the campaign was given")->check(CLI::Range(1, 10'000'000));
  point->add_option("--duration-s", pa->duration_s, "as the campaign was given")->check(CLI::PositiveNumber);

  auto collect_dir = std::make_shared<std::string>();
  auto* collect = cmd->add_subcommand("collect", "aggregate a results directory's points into campaign.{json,md,svg} "
                                                 "and list the points without a result");
  collect->add_option("dir", *collect_dir, "results directory")->required()->check(CLI::ExistingDirectory);

  return {cmd, [a, pa, point, collect, collect_dir] {
            if (point->parsed()) {
              const CampaignInput in = input_of(pa->file, pa->samples, pa->duration_s);
              fs::path out;
              if (!pa->out.empty()) {
                out = pa->out;
              } else {
                try {
                  out = fs::path("runs") / scenario::load_campaign(in.file, in.overrides).name;
                } catch (const std::exception& e) {
                  std::cerr << "campaign run-point: error: " << e.what() << "\n";
                  return 1;
                }
              }
              return run_campaign_point(in, out, pa->index);
            }
            if (collect->parsed()) return collect_campaign(*collect_dir, true);
            if (a->file.empty()) {
              std::cerr << "campaign: error: expected a campaign file (or run-point / collect)\n";
              return 1;
            }
            if (!fs::is_regular_file(a->file)) {
              std::cerr << "campaign: error: no such file: " << a->file << "\n";
              return 1;
            }
            return run_campaign(*a);
          }};
}

}  // namespace tandem::app
