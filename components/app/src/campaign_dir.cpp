#include "campaign_dir.hpp"

#include <unistd.h>

#include <chrono>
#include <fstream>
#include <iostream>

#include "data_dir.hpp"
#include "deployment.hpp"
#include "run_host.hpp"
#include "run_options.hpp"
#include "tandem/common/json_reader.hpp"
#include "tandem/scenario/scenario.hpp"

namespace tandem::app {

namespace fs = std::filesystem;
using scenario::Campaign;
using scenario::CampaignPoint;
using scenario::PointResult;

namespace {
nlohmann::json input_json(const CampaignInput& in) {
  return {{"file", in.file},
          {"shown", in.shown},
          {"samples", in.overrides.samples ? nlohmann::json(*in.overrides.samples) : nlohmann::json(nullptr)},
          {"duration_s", in.overrides.duration_s ? nlohmann::json(*in.overrides.duration_s) : nlohmann::json(nullptr)}};
}
}  // namespace

LoadedCampaign load_campaign_input(const CampaignInput& in) {
  LoadedCampaign lc;
  lc.input = in;
  lc.campaign = scenario::load_campaign(in.file, in.overrides);
  scenario::set_display_paths(lc.campaign, in.shown);
  lc.base = scenario::campaign_base_config(lc.campaign);
  return lc;
}

fs::path point_dir(const fs::path& out, const CampaignPoint& p) { return out / "points" / p.name; }

void write_json_file_atomically(const fs::path& path, const nlohmann::json& j) {
  const fs::path tmp = path.string() + ".tmp" + std::to_string(getpid());
  {
    std::ofstream o(tmp);
    o << j.dump(2) << "\n";
    if (!o.flush()) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, path);
}

void bind_campaign_dir(const fs::path& out, const CampaignInput& in) {
  fs::create_directories(out);
  const fs::path f = out / "campaign-input.json";
  if (fs::exists(f)) {
    // The same campaign file and overrides (however the path to it was spelled).
    CampaignInput there = read_campaign_dir(out);
    there.shown = in.shown;
    if (input_json(there) != input_json(in))
      throw std::runtime_error(out.string() + " holds the points of another campaign or of other overrides (" +
                               f.string() + ": " + input_json(there).dump() + "; this run: " + input_json(in).dump() +
                               "): use another --out");
    return;
  }
  write_json_file_atomically(f, input_json(in));
}

CampaignInput read_campaign_dir(const fs::path& out) {
  const std::string f = (out / "campaign-input.json").string();
  const nlohmann::json j = config::read_json_file(f);
  config::JsonReader r(j, f);
  CampaignInput in;
  in.file = r.string("file");
  in.shown = r.string("shown", in.file);
  if (!r.raw("samples").is_null()) in.overrides.samples = static_cast<std::size_t>(j.at("samples").get<uint64_t>());
  if (!r.raw("duration_s").is_null()) in.overrides.duration_s = j.at("duration_s").get<double>();
  r.done();
  return in;
}

void write_point_configs(const LoadedCampaign& lc, const fs::path& out) {
  for (const auto& p : scenario::campaign_points(lc.campaign)) {
    const nlohmann::json e = scenario::campaign_point_config(lc.campaign, lc.base, p);
    const fs::path dir = point_dir(out, p);
    scenario::parse_scenario(e, (dir / "scenario.json").string());
    fs::create_directories(dir);
    const fs::path f = dir / "scenario.json";
    // Rewritten only when it changed: a resumed campaign leaves its points' files alone.
    if (fs::exists(f)) {
      try {
        if (config::read_json_file(f.string()) == e) continue;
      } catch (const std::exception&) {
      }
    }
    write_json_file_atomically(f, e);
  }
}

std::optional<PointResult> read_point_result(const Campaign& c, const fs::path& out, const CampaignPoint& p) {
  const fs::path f = point_dir(out, p) / "point.json";
  if (!fs::exists(f)) return std::nullopt;
  try {
    return scenario::point_result_from_json(c, p, config::read_json_file(f.string()));
  } catch (const std::exception& e) {
    return scenario::point_result_failed(p, f.string() + ": " + e.what());
  }
}

void write_point_result(const Campaign& c, const fs::path& out, const PointResult& r) {
  write_json_file_atomically(point_dir(out, r.point) / "point.json", scenario::point_result_json(c, r));
}

int run_campaign_point(const CampaignInput& in, const fs::path& out, std::size_t index) {
  LoadedCampaign lc;
  CampaignPoint p;
  fs::path dir;
  try {
    lc = load_campaign_input(in);
    bind_campaign_dir(out, in);
    p = scenario::campaign_point(lc.campaign, index);
    dir = point_dir(out, p);
    const nlohmann::json e = scenario::campaign_point_config(lc.campaign, lc.base, p);
    scenario::parse_scenario(e, (dir / "scenario.json").string());
    fs::create_directories(dir);
    write_json_file_atomically(dir / "scenario.json", e);
    // A result of an earlier attempt must not survive this one.
    for (const char* f : {"point.json", "summary.json", "timing.json"}) fs::remove(dir / f);
  } catch (const std::exception& e) {
    std::cerr << "campaign run-point: error: " << e.what() << "\n";
    return 1;
  }
  const Campaign& c = lc.campaign;
  RunArgs a;
  a.scenario_path = (dir / "scenario.json").string();
  a.deploy_path = c.deploy_path;
  a.dds = c.dds;
  if (c.dds != "local") a.domain = c.domain_base + static_cast<uint32_t>(index);
  a.runs_dir = (out / "points").string();
  a.name = p.name;
  a.progress = false;
  a.digests = false;
  const auto t0 = std::chrono::steady_clock::now();
  int rc = 1;
  try {
    // One process: hosted here (no fork); several: launched as the deployment says.
    rc = load_deployment(c.deploy_path).processes.size() == 1 ? run_here(a) : launch(a, self_exe_path());
  } catch (const std::exception& e) {
    std::cerr << "campaign run-point: run failed: " << e.what() << "\n";
    rc = 1;
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  PointResult r;
  try {
    r = scenario::point_result_from_summary(c, p, config::read_json_file((dir / "summary.json").string()));
    if (rc != 0 && r.completed) r = scenario::point_result_failed(p, "the run exited with code " + std::to_string(rc));
  } catch (const std::exception& e) {
    r = scenario::point_result_failed(p, std::string(e.what()) + (rc != 0 ? " (exit code " + std::to_string(rc) + ")" : ""));
  }
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  try {
    write_point_result(c, out, r);
    write_json_file_atomically(dir / "timing.json", {{"wall_s", wall_s}, {"host", host}});
  } catch (const std::exception& e) {
    std::cerr << "campaign run-point: error: " << e.what() << "\n";
    return 1;
  }
  std::cout << "campaign " << c.name << ": point " << index << " (" << p.name << ") "
            << (r.completed ? (r.predicate_failed ? "completed, failed_when holds" : "completed") : "failed: " + r.failure)
            << ", final digest " << (r.final_digest.empty() ? "-" : r.final_digest) << ", " << wall_s << " s\n";
  return r.completed ? 0 : 2;
}

int collect_campaign(const fs::path& out, bool print, std::vector<std::size_t>* missing) {
  LoadedCampaign lc;
  try {
    const CampaignInput in = read_campaign_dir(out);
    lc.input = in;
    lc.campaign = scenario::load_campaign(in.file, in.overrides);
    scenario::set_display_paths(lc.campaign, in.shown);
  } catch (const std::exception& e) {
    std::cerr << "campaign collect: error: " << e.what() << "\n";
    return 1;
  }
  const Campaign& c = lc.campaign;
  std::vector<PointResult> results;
  for (const auto& p : scenario::campaign_points(c)) {
    auto r = read_point_result(c, out, p);
    results.push_back(r ? *r : scenario::point_result_failed(p, "no result (not run yet, or its run or task was killed)"));
    if (!results.back().completed && missing) missing->push_back(p.index);
  }
  const auto s = scenario::summarize_campaign(c, results);
  try {
    write_json_file_atomically(out / "campaign.json", scenario::campaign_json(c, results, s));
    const std::string md = scenario::campaign_markdown(c, results, s);
    std::ofstream(out / "campaign.md") << md;
    std::ofstream(out / "campaign.svg") << scenario::campaign_svg(c, results, s);
    if (print) std::cout << md << "\nwrote " << (out / "campaign.md").string() << ", campaign.svg, campaign.json\n";
  } catch (const std::exception& e) {
    std::cerr << "campaign collect: error: " << e.what() << "\n";
    return 1;
  }
  std::size_t incomplete = 0;
  for (const auto& r : results) incomplete += r.completed ? 0 : 1;
  if (incomplete > 0)
    std::cerr << "campaign " << c.name << ": " << incomplete << " of " << results.size()
              << " points have no completed run (listed in campaign.md); rerun them with the same command "
                 "(local) or --resubmit-failed (slurm)\n";
  return incomplete == 0 ? 0 : 2;
}

}  // namespace tandem::app
