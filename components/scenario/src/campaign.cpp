#include "tandem/scenario/campaign.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "tandem/common/json_reader.hpp"

namespace tandem::scenario {

namespace fs = std::filesystem;
using config::ConfigError;
using config::JsonReader;

namespace {
constexpr double kKmHToMS = 1000.0 / 3600.0;
/// The paper's "tracking errors are large when the wind speed is greater than 40 km/h".
constexpr double kPaperKneeKmH = 40.0;

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}
}  // namespace

Campaign load_campaign(const std::string& path) {
  const nlohmann::json j = config::read_json_file(path);
  JsonReader r(j, path);
  Campaign c;
  c.file = path;
  const fs::path dir = fs::path(path).parent_path();
  c.name = r.string("name");
  if (c.name.empty() || c.name.find('/') != std::string::npos) r.fail_key("name", "expected a non-empty name without '/'");
  r.string("description", "");
  c.scenario_path = (dir / r.string("scenario")).lexically_normal().string();
  if (!fs::is_regular_file(c.scenario_path)) r.fail_key("scenario", "no such file: " + c.scenario_path);
  c.deploy_path = (dir / r.string("deploy")).lexically_normal().string();
  if (!fs::is_regular_file(c.deploy_path)) r.fail_key("deploy", "no such file: " + c.deploy_path);
  if (r.has("duration_s")) c.duration_s = r.number_in("duration_s", 0.001, 86400.0);
  {
    const auto v = r.numbers("wind_direction_world", 3);
    const Eigen::Vector3d d(v[0], v[1], v[2]);
    if (d.norm() < 1e-9) r.fail_key("wind_direction_world", "must not be the zero vector");
    c.wind_direction_world = d.normalized();
  }
  {
    auto w = r.child("wind_speeds_km_h");
    for (std::size_t i = 0; i < w.array_size(); ++i) {
      const double v = w.element(i).as_number_in(0.0, 360.0);
      if (i > 0 && v <= c.wind_speeds_km_h.back()) w.element(i).fail("wind speeds must increase strictly");
      c.wind_speeds_km_h.push_back(v);
    }
    if (c.wind_speeds_km_h.size() < 2) w.fail("expected at least 2 wind speeds");
  }
  c.keep_scenario_wind = r.boolean("keep_scenario_wind", false);
  {
    auto ss = r.child("series");
    if (ss.array_size() < 1) ss.fail("expected at least one series");
    for (std::size_t i = 0; i < ss.array_size(); ++i) {
      auto s = ss.element(i);
      CampaignSeries cs;
      cs.label = s.string("label");
      cs.payload_mass_kg = s.number_in("payload_mass_kg", 0.01, 1000.0);
      s.done();
      c.series.push_back(cs);
    }
  }
  if (r.has("overrides")) c.overrides = r.strings("overrides");
  c.knee_factor = r.number_in("knee_factor", 1.0, 100.0, 2.0);
  c.dds = r.one_of("dds", {"local", "cyclonedds", "fastdds"}, "local");
  if (r.has("domain_base")) c.domain_base = static_cast<uint32_t>(r.integer_in("domain_base", 0, 232));
  if (r.has("workers")) c.workers = static_cast<uint32_t>(r.integer_in("workers", 1, 64));
  c.run_timeout_s = r.number_in("run_timeout_s", 1.0, 86400.0, 1800.0);
  r.done();
  if (c.dds != "local" && c.domain_base + campaign_plan(c).size() - 1 > 232)
    throw ConfigError(path + ": $.domain_base: the runs' domains (one each) would exceed 232");
  return c;
}

std::vector<CampaignRun> campaign_plan(const Campaign& c) {
  std::vector<CampaignRun> plan;
  for (std::size_t s = 0; s < c.series.size(); ++s) {
    for (const double w : c.wind_speeds_km_h) {
      CampaignRun r;
      r.index = plan.size();
      r.series = s;
      r.wind_km_h = w;
      char name[64];
      std::snprintf(name, sizeof name, "s%zu-w%05.1f", s + 1, w);
      r.name = name;
      plan.push_back(r);
    }
  }
  return plan;
}

nlohmann::json campaign_run_config(const Campaign& c, const nlohmann::json& base_effective, const CampaignRun& r) {
  nlohmann::json e = base_effective;
  const Eigen::Vector3d w = c.wind_direction_world * (r.wind_km_h * kKmHToMS);
  e["name"] = c.name + "-" + r.name;
  e["description"] = "campaign " + c.name + ": " + c.series[r.series].label + ", constant wind " +
                     fmt("%.1f", r.wind_km_h) + " km/h";
  e["wind"]["constant_v_world_m_s"] = {w.x(), w.y(), w.z()};
  if (!c.keep_scenario_wind) e["wind"]["windows"] = nlohmann::json::array();
  e["payload"]["mass_kg"] = c.series[r.series].payload_mass_kg;
  return e;
}

Knee find_knee(const std::vector<CampaignResult>& rs, double factor) {
  Knee k;
  if (rs.empty() || !rs.front().ok) {
    k.note = "the calm run failed: no reference";
    return k;
  }
  k.calm_rms_m = rs.front().rms_m;
  const double limit = factor * k.calm_rms_m;
  for (std::size_t i = 1; i < rs.size(); ++i) {
    const CampaignResult& prev = rs[i - 1];
    const CampaignResult& cur = rs[i];
    if (!cur.ok) {
      k.wind_km_h = cur.run.wind_km_h;
      k.note = "the run at " + fmt("%.1f", cur.run.wind_km_h) + " km/h failed (" + cur.failure + ")";
      return k;
    }
    if (cur.rms_m >= limit) {
      // prev.rms < limit <= cur.rms: linear interpolation between the two levels.
      const double a = (limit - prev.rms_m) / (cur.rms_m - prev.rms_m);
      k.wind_km_h = prev.run.wind_km_h + a * (cur.run.wind_km_h - prev.run.wind_km_h);
      k.note = "RMS reaches " + fmt("%.3g", factor) + " x calm (" + fmt("%.3f", limit) + " m) between " +
               fmt("%.1f", prev.run.wind_km_h) + " and " + fmt("%.1f", cur.run.wind_km_h) + " km/h";
      return k;
    }
  }
  k.note = "RMS stays below " + fmt("%.3g", factor) + " x calm (" + fmt("%.3f", limit) + " m) up to " +
           fmt("%.1f", rs.back().run.wind_km_h) + " km/h";
  return k;
}

namespace {
std::vector<CampaignResult> of_series(const std::vector<CampaignResult>& all, std::size_t s) {
  std::vector<CampaignResult> out;
  for (const auto& r : all)
    if (r.run.series == s) out.push_back(r);
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.run.wind_km_h < b.run.wind_km_h; });
  return out;
}
}  // namespace

std::string campaign_markdown(const Campaign& c, const std::vector<CampaignResult>& results, const std::vector<Knee>& knees) {
  std::ostringstream o;
  o << "# Campaign " << c.name << "\n\nGenerated by `tandem campaign " << c.file << "` from " << results.size()
    << " runs of " << c.scenario_path << (c.duration_s ? " (" + fmt("%g", *c.duration_s) + " s each)" : std::string())
    << " with a constant wind along [" << fmt("%g", c.wind_direction_world.x()) << ", " << fmt("%g", c.wind_direction_world.y())
    << ", " << fmt("%g", c.wind_direction_world.z()) << "]" << (c.keep_scenario_wind ? " added to" : " in place of")
    << " the scenario's wind windows. The knee of a series: where its tracking RMS first reaches " << fmt("%g", c.knee_factor)
    << " x its calm run's, interpolated between levels.\n\n";
  o << "| series | wind [km/h] | wind [m/s] | tracking RMS after 20 s [m] | x | y | z | d after 20 s [m] | wall [s] |\n";
  o << "|---|---:|---:|---:|---:|---:|---:|---|---:|\n";
  for (const auto& r : results) {
    o << "| " << c.series[r.run.series].label << " | " << fmt("%.1f", r.run.wind_km_h) << " | "
      << fmt("%.2f", r.run.wind_km_h * kKmHToMS) << " | ";
    if (r.ok) {
      o << fmt("%.3f", r.rms_m) << " | " << fmt("%.3f", r.rms_x_m) << " | " << fmt("%.3f", r.rms_y_m) << " | "
        << fmt("%.3f", r.rms_z_m) << " | " << fmt("%.2f", r.d_min_m) << " .. " << fmt("%.2f", r.d_max_m) << " | "
        << fmt("%.1f", r.wall_s) << " |\n";
    } else {
      o << "failed: " << r.failure << " | | | | | " << fmt("%.1f", r.wall_s) << " |\n";
    }
  }
  o << "\n";
  for (std::size_t s = 0; s < c.series.size(); ++s) {
    const Knee& k = knees[s];
    o << "- **" << c.series[s].label << "**: knee "
      << (k.wind_km_h ? "at " + fmt("%.1f", *k.wind_km_h) + " km/h" : std::string("not reached")) << " (" << k.note
      << "; paper: about " << fmt("%.0f", kPaperKneeKmH) << " km/h).\n";
  }
  return o.str();
}

std::string campaign_svg(const Campaign& c, const std::vector<CampaignResult>& results, const std::vector<Knee>& knees) {
  const double W = 720, H = 440, L = 70, R = 20, T = 40, B = 60;
  const double x_max = c.wind_speeds_km_h.back() > 0 ? c.wind_speeds_km_h.back() : 1.0;
  // A logarithmic RMS axis: the errors span centimetres in calm air to the formation being
  // blown away (hundreds of metres), and the knee must be visible at both ends.
  double lo = 1e300, hi = 0;
  for (const auto& r : results)
    if (r.ok && r.rms_m > 0) lo = std::min(lo, r.rms_m), hi = std::max(hi, r.rms_m);
  if (hi <= 0) lo = 0.1, hi = 1.0;
  const int d_lo = static_cast<int>(std::floor(std::log10(lo))), d_hi = std::max(d_lo + 1, static_cast<int>(std::ceil(std::log10(hi))));
  const auto X = [&](double w) { return L + (W - L - R) * (w - c.wind_speeds_km_h.front()) / (x_max - c.wind_speeds_km_h.front()); };
  const auto Y = [&](double v) { return H - B - (H - T - B) * (std::log10(std::max(v, 1e-12)) - d_lo) / (d_hi - d_lo); };
  const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"};
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"" << W / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"14\">" << c.name
    << ": payload tracking RMS after 20 s against constant wind</text>\n";
  o << "<line x1=\"" << L << "\" y1=\"" << H - B << "\" x2=\"" << W - R << "\" y2=\"" << H - B << "\" stroke=\"black\"/>\n";
  o << "<line x1=\"" << L << "\" y1=\"" << T << "\" x2=\"" << L << "\" y2=\"" << H - B << "\" stroke=\"black\"/>\n";
  for (const double w : c.wind_speeds_km_h)
    o << "<text x=\"" << X(w) << "\" y=\"" << H - B + 16 << "\" text-anchor=\"middle\">" << fmt("%g", w) << "</text>\n";
  for (int e = d_lo; e <= d_hi; ++e) {
    const double v = std::pow(10.0, e);
    o << "<text x=\"" << L - 6 << "\" y=\"" << Y(v) + 4 << "\" text-anchor=\"end\">" << fmt("%g", v) << "</text>\n";
    o << "<line x1=\"" << L << "\" y1=\"" << Y(v) << "\" x2=\"" << W - R << "\" y2=\"" << Y(v) << "\" stroke=\"#ddd\"/>\n";
  }
  o << "<text x=\"" << (L + W - R) / 2 << "\" y=\"" << H - 20 << "\" text-anchor=\"middle\">wind speed [km/h]</text>\n";
  o << "<text transform=\"translate(18," << (T + H - B) / 2 << ") rotate(-90)\" text-anchor=\"middle\">RMS [m] (log scale)</text>\n";
  if (kPaperKneeKmH <= x_max)
    o << "<line x1=\"" << X(kPaperKneeKmH) << "\" y1=\"" << T << "\" x2=\"" << X(kPaperKneeKmH) << "\" y2=\"" << H - B
      << "\" stroke=\"gray\" stroke-dasharray=\"6,4\"/><text x=\"" << X(kPaperKneeKmH) + 4 << "\" y=\"" << T + 12
      << "\" fill=\"gray\">paper: 40 km/h</text>\n";
  for (std::size_t s = 0; s < c.series.size(); ++s) {
    const char* col = colours[s % 5];
    std::ostringstream pts;
    for (const auto& r : of_series(results, s)) {
      if (!r.ok) {
        o << "<text x=\"" << X(r.run.wind_km_h) << "\" y=\"" << T + 30 + 14 * s << "\" fill=\"" << col
          << "\" text-anchor=\"middle\">failed</text>\n";
        continue;
      }
      pts << X(r.run.wind_km_h) << "," << Y(r.rms_m) << " ";
      o << "<circle cx=\"" << X(r.run.wind_km_h) << "\" cy=\"" << Y(r.rms_m) << "\" r=\"3.5\" fill=\"" << col << "\"/>\n";
    }
    o << "<polyline fill=\"none\" stroke=\"" << col << "\" stroke-width=\"2\" points=\"" << pts.str() << "\"/>\n";
    if (knees[s].wind_km_h)
      o << "<line x1=\"" << X(*knees[s].wind_km_h) << "\" y1=\"" << T << "\" x2=\"" << X(*knees[s].wind_km_h)
        << "\" y2=\"" << H - B << "\" stroke=\"" << col << "\" stroke-dasharray=\"2,3\"/>\n";
    o << "<rect x=\"" << L + 12 << "\" y=\"" << T + 8 + 16 * s << "\" width=\"12\" height=\"3\" fill=\"" << col << "\"/>"
      << "<text x=\"" << L + 30 << "\" y=\"" << T + 13 + 16 * s << "\">" << c.series[s].label
      << (knees[s].wind_km_h ? " (knee " + fmt("%.1f", *knees[s].wind_km_h) + " km/h)" : std::string(" (no knee)"))
      << "</text>\n";
  }
  o << "</svg>\n";
  return o.str();
}

nlohmann::json campaign_json(const Campaign& c, const std::vector<CampaignResult>& results, const std::vector<Knee>& knees) {
  nlohmann::json j;
  j["campaign"] = c.name;
  j["file"] = c.file;
  j["scenario"] = c.scenario_path;
  j["knee_factor"] = c.knee_factor;
  j["paper_knee_km_h"] = kPaperKneeKmH;
  j["runs"] = nlohmann::json::array();
  for (const auto& r : results) {
    nlohmann::json x = {{"name", r.run.name}, {"series", c.series[r.run.series].label},
                        {"payload_mass_kg", c.series[r.run.series].payload_mass_kg}, {"wind_km_h", r.run.wind_km_h},
                        {"ok", r.ok}, {"wall_s", r.wall_s}};
    if (r.ok) {
      x["tracking_rms_after_20_s_m"] = r.rms_m;
      x["tracking_rms_after_20_s_xyz_m"] = {r.rms_x_m, r.rms_y_m, r.rms_z_m};
      x["d_after_20_s_m"] = {r.d_min_m, r.d_max_m};
    } else {
      x["failure"] = r.failure;
    }
    j["runs"].push_back(x);
  }
  j["series"] = nlohmann::json::array();
  for (std::size_t s = 0; s < c.series.size(); ++s) {
    j["series"].push_back({{"label", c.series[s].label},
                           {"payload_mass_kg", c.series[s].payload_mass_kg},
                           {"calm_rms_m", knees[s].calm_rms_m},
                           {"knee_km_h", knees[s].wind_km_h ? nlohmann::json(*knees[s].wind_km_h) : nlohmann::json(nullptr)},
                           {"knee_note", knees[s].note}});
  }
  return j;
}

}  // namespace tandem::scenario
