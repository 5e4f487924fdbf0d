// The Slurm engine of `tandem campaign` (campaign_dir.hpp): one job array over the points that
// have no completed result, written to DIR/slurm/submit-K.sbatch with its point list
// DIR/slurm/submit-K.points, submitted with sbatch; then a collect job with afterok on the
// array. A cluster's MaxArraySize bounds the array's indices: with more points than that, each
// task runs several points one after the other (packing). What was submitted is kept in
// DIR/slurm/submissions.json; --resubmit-failed submits the points that still have no
// completed result once the earlier jobs have left the queue.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>

#include "campaign_dir.hpp"
#include "data_dir.hpp"
#include "tandem/common/json_reader.hpp"

namespace tandem::app {

namespace fs = std::filesystem;

namespace {

/// A single-quoted shell word.
std::string sh(const std::string& s) {
  std::string o = "'";
  for (const char ch : s) o += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return o + "'";
}

/// Runs a command (no shell, PATH searched), returns its exit code and stdout.
int capture(const std::vector<std::string>& argv, std::string& out, bool quiet = false) {
  int pipefd[2];
  if (pipe(pipefd) != 0) return -1;
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    dup2(pipefd[1], STDOUT_FILENO);
    if (quiet) {  // a probe's complaints (no cluster configured) are not its answer
      const int null_fd = open("/dev/null", O_WRONLY);
      if (null_fd >= 0) dup2(null_fd, STDERR_FILENO);
    }
    close(pipefd[0]);
    close(pipefd[1]);
    std::vector<char*> v;
    for (const auto& a : argv) v.push_back(const_cast<char*>(a.c_str()));
    v.push_back(nullptr);
    execvp(v[0], v.data());
    std::fprintf(stderr, "campaign: cannot run %s\n", v[0]);
    _exit(127);
  }
  close(pipefd[1]);
  char buf[4096];
  ssize_t n;
  out.clear();
  while ((n = read(pipefd[0], buf, sizeof buf)) > 0) out.append(buf, static_cast<std::size_t>(n));
  close(pipefd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

std::string trim(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  std::size_t i = 0;
  while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
  return s.substr(i);
}

/// MaxArraySize of the cluster (`scontrol show config`), or nullopt.
std::optional<uint32_t> cluster_max_array_size() {
  std::string out;
  if (capture({"scontrol", "show", "config"}, out, true) != 0) return std::nullopt;
  std::smatch m;
  if (std::regex_search(out, m, std::regex("MaxArraySize\\s*=\\s*([0-9]+)"))) return static_cast<uint32_t>(std::stoul(m[1]));
  return std::nullopt;
}

/// Job ids of an earlier submission still in the queue.
std::vector<std::string> still_queued(const nlohmann::json& submissions) {
  std::vector<std::string> q;
  for (const auto& s : submissions) {
    for (const char* k : {"array_job", "collect_job"}) {
      if (!s.contains(k) || !s[k].is_string()) continue;
      std::string out;
      if (capture({"squeue", "-h", "-j", s[k].get<std::string>(), "-o", "%i"}, out, true) == 0 && !trim(out).empty())
        q.push_back(s[k].get<std::string>());
    }
  }
  return q;
}

std::string point_args(const CampaignInput& in, const fs::path& out) {
  std::string a = " --out " + sh(fs::absolute(out).string());
  if (in.overrides.samples) a += " --samples " + std::to_string(*in.overrides.samples);
  if (in.overrides.duration_s) {
    char b[64];
    std::snprintf(b, sizeof b, "%.17g", *in.overrides.duration_s);
    a += " --duration-s " + std::string(b);
  }
  return a;
}

}  // namespace

int submit_campaign_to_slurm(const LoadedCampaign& lc, const fs::path& out_rel, const SlurmOptions& o) {
  const scenario::Campaign& c = lc.campaign;
  const fs::path out = fs::absolute(out_rel).lexically_normal();
  const fs::path sdir = out / "slurm";
  const fs::path subs_file = sdir / "submissions.json";
  try {
    fs::create_directories(sdir / "logs");
    nlohmann::json subs = fs::exists(subs_file) ? config::read_json_file(subs_file.string()) : nlohmann::json::array();
    if (!o.dry_run) {
      bool submitted_before = false;
      for (const auto& s : subs) submitted_before = submitted_before || s.contains("array_job");
      if (submitted_before && !o.resubmit_failed) {
        std::cerr << "campaign: error: " << out.string() << " was submitted before (" << subs_file.string()
                  << "): `tandem campaign collect " << out.string() << "` aggregates it, --resubmit-failed submits its "
                  << "points without a result again\n";
        return 1;
      }
      if (o.resubmit_failed && !submitted_before) {
        std::cerr << "campaign: error: --resubmit-failed: nothing was submitted to Slurm from " << out.string() << "\n";
        return 1;
      }
      const auto queued = still_queued(subs);
      if (!queued.empty()) {
        std::string ids;
        for (const auto& q : queued) ids += " " + q;
        std::cerr << "campaign: error: jobs of an earlier submission are still queued or running:" << ids
                  << " (wait for them, or scancel them)\n";
        return 1;
      }
    }
    // The points to run: those without a completed result.
    std::vector<std::size_t> todo;
    std::vector<std::string> failed_names;
    for (const auto& p : scenario::campaign_points(c)) {
      const auto r = read_point_result(c, out, p);
      if (r && r->completed) continue;
      todo.push_back(p.index);
      if (r || o.resubmit_failed) failed_names.push_back(p.name + (r ? ": " + r->failure : ": no result"));
    }
    if (o.resubmit_failed) {
      std::cout << "campaign " << c.name << ": " << todo.size() << " point(s) without a completed result:\n";
      for (const auto& f : failed_names) std::cout << "  " << f << "\n";
    }
    if (todo.empty()) {
      std::cout << "campaign " << c.name << ": every point has a completed result; nothing to submit\n";
      return collect_campaign(out, true);
    }
    uint32_t max_size = 1001;
    if (o.max_array_size) max_size = *o.max_array_size;
    else if (const auto m = cluster_max_array_size()) max_size = *m;
    // Array indices are 0 .. MaxArraySize-1: pack ceil(n / MaxArraySize) points per task.
    const std::size_t per_task = (todo.size() + max_size - 1) / max_size;
    const std::size_t tasks = (todo.size() + per_task - 1) / per_task;
    const std::size_t k = subs.size() + 1;
    const fs::path points_file = sdir / ("submit-" + std::to_string(k) + ".points");
    const fs::path script = sdir / ("submit-" + std::to_string(k) + ".sbatch");
    {
      std::ofstream pf(points_file);
      for (const auto i : todo) pf << i << "\n";
    }
    const std::string self = self_exe_path();
    std::ostringstream s;
    s << "#!/bin/bash\n"
      << "# tandem campaign " << c.name << ", submission " << k << ": " << todo.size() << " point(s) in " << tasks
      << " task(s) of up to " << per_task << " (MaxArraySize " << max_size << ").\n"
      << "# Task t runs the points on lines t*" << per_task << " .. t*" << per_task << "+" << per_task - 1 << " of "
      << points_file.filename().string() << ".\n"
      << "#SBATCH --job-name=" << "tandem-" << c.name << "\n"
      << "#SBATCH --array=0-" << tasks - 1 << (o.array_max ? "%" + std::to_string(*o.array_max) : std::string()) << "\n"
      << "#SBATCH --cpus-per-task=" << o.cpus_per_task << "\n"
      << "#SBATCH --output=" << (sdir / "logs").string() << "/task-%A_%a.out\n";
    if (o.partition) s << "#SBATCH --partition=" << *o.partition << "\n";
    if (o.time) s << "#SBATCH --time=" << *o.time << "\n";
    for (const auto& x : o.sbatch_args) s << "#SBATCH " << x << "\n";
    s << "set -u\n"
      << "mapfile -t points < " << sh(points_file.string()) << "\n"
      << "first=$((SLURM_ARRAY_TASK_ID * " << per_task << "))\n"
      << "rc=0\n"
      << "for ((i = first; i < first + " << per_task << " && i < ${#points[@]}; i++)); do\n"
      << "  " << sh(self) << " campaign run-point " << sh(lc.input.file) << " \"${points[i]}\"" << point_args(lc.input, out)
      << " || rc=1\n"
      << "done\n"
      << "exit $rc\n";
    std::ofstream(script) << s.str();
    fs::permissions(script, fs::perms::owner_exec | fs::perms::owner_read | fs::perms::owner_write);

    std::vector<std::string> common;
    if (o.partition) common.push_back("--partition=" + *o.partition);
    for (const auto& x : o.sbatch_args) common.push_back(x);
    std::vector<std::string> array_cmd = {"sbatch", "--parsable", script.string()};
    const std::string collect_wrap = sh(self) + " campaign collect " + sh(out.string());
    auto collect_cmd = [&](const std::string& job) {
      std::vector<std::string> v = {"sbatch", "--parsable", "--job-name=tandem-" + c.name + "-collect",
                                    "--dependency=afterok:" + job, "--kill-on-invalid-dep=yes",
                                    "--output=" + (sdir / "logs").string() + "/collect-%j.out"};
      v.insert(v.end(), common.begin(), common.end());
      v.push_back("--wrap=" + collect_wrap);
      return v;
    };
    auto show = [](const std::vector<std::string>& v) {
      std::string t;
      for (const auto& a : v) t += (t.empty() ? "" : " ") + sh(a);
      return t;
    };
    std::cout << "campaign " << c.name << ": " << todo.size() << " point(s) in " << tasks << " array task(s), " << per_task
              << " per task (MaxArraySize " << max_size << "); script " << script.string() << "\n";
    nlohmann::json sub = {{"submission", k}, {"script", script.string()}, {"points_file", points_file.string()},
                          {"points", todo.size()}, {"tasks", tasks}, {"per_task", per_task}, {"max_array_size", max_size}};
    if (o.dry_run) {
      std::cout << "dry run: would submit\n  " << show(array_cmd) << "\n  " << show(collect_cmd("<array job id>")) << "\n";
      return 0;
    }
    std::string jid;
    if (capture(array_cmd, jid) != 0 || trim(jid).empty()) {
      std::cerr << "campaign: error: sbatch failed: " << show(array_cmd) << "\n";
      return 1;
    }
    jid = trim(jid);
    jid = jid.substr(0, jid.find(';'));  // "id;cluster"
    sub["array_job"] = jid;
    std::string cid;
    if (capture(collect_cmd(jid), cid) == 0 && !trim(cid).empty()) sub["collect_job"] = trim(cid).substr(0, trim(cid).find(';'));
    else std::cerr << "campaign: warning: the collect job was not submitted: run `tandem campaign collect " << out.string() << "`\n";
    subs.push_back(sub);
    write_json_file_atomically(subs_file, subs);
    std::cout << "submitted array job " << jid << " and collect job " << sub.value("collect_job", std::string("-"))
              << " (afterok); when they are done: " << out.string() << "/campaign.md, or `tandem campaign collect "
              << out.string() << "`\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "campaign: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace tandem::app
