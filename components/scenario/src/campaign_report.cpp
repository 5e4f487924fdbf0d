// The aggregation of a campaign's per-point results and its outputs (campaign.hpp): only the
// points' parameters, measures and digests go in, so any engine's points give the same bytes.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "tandem/scenario/campaign.hpp"

namespace tandem::scenario {

namespace {

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

/// A parameter value as a table shows it: its label if it has one, else the number or JSON.
std::string show_value(const CampaignParameter& q, const nlohmann::json& v) {
  if (q.kind == ParameterKind::Values && !q.labels.empty())
    for (std::size_t i = 0; i < q.values.size(); ++i)
      if (q.values[i] == v) return q.labels[i];
  if (v.is_number()) return fmt("%.6g", v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

std::vector<std::size_t> grid_indices(const Campaign& c) {
  std::vector<std::size_t> g;
  for (std::size_t k = 0; k < c.parameters.size(); ++k)
    if (c.parameters[k].grid()) g.push_back(k);
  return g;
}

nlohmann::json num_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

/// The knee parameter's position among the grid parameters and the stride of its levels in
/// cell numbers (cells are numbered with the first grid parameter slowest).
struct KneeAxis {
  std::size_t param = 0, levels = 0, stride = 1;
};
KneeAxis knee_axis(const Campaign& c) {
  KneeAxis a;
  std::size_t stride = 1;
  for (std::size_t k = c.parameters.size(); k-- > 0;) {
    if (!c.parameters[k].grid()) continue;
    if (c.parameters[k].name == c.knee->along) {
      a.param = k;
      a.levels = c.parameters[k].values.size();
      a.stride = stride;
    }
    stride *= c.parameters[k].values.size();
  }
  return a;
}

std::size_t measure_index(const Campaign& c, const std::string& name) {
  for (std::size_t m = 0; m < c.measures.size(); ++m)
    if (c.measures[m].name == name) return m;
  return 0;
}

std::string series_label(const Campaign& c, const CellAggregate& cell, std::size_t skip_param) {
  std::string label;
  std::size_t gi = 0;
  for (std::size_t k = 0; k < c.parameters.size(); ++k) {
    if (!c.parameters[k].grid()) continue;
    if (k != skip_param) label += (label.empty() ? "" : ", ") + show_value(c.parameters[k], cell.grid_values[gi]);
    ++gi;
  }
  return label.empty() ? "all points" : label;
}

}  // namespace

double quantile_sorted(const std::vector<double>& s, double q) {
  if (s.empty()) return std::nan("");
  const double h = q * static_cast<double>(s.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, s.size() - 1);
  return s[lo] + (h - static_cast<double>(lo)) * (s[hi] - s[lo]);
}

CampaignSummary summarize_campaign(const Campaign& c, const std::vector<PointResult>& results) {
  CampaignSummary out;
  const auto grid = grid_indices(c);
  out.cells.resize(c.grid_cells());
  for (std::size_t i = 0; i < out.cells.size(); ++i) {
    out.cells[i].cell = i;
    const CampaignPoint p0 = campaign_point(c, i * c.samples);
    for (const std::size_t k : grid) out.cells[i].grid_values.push_back(p0.values[k]);
  }
  // Per cell and measure, the values in point order (the order fixes every sum's rounding).
  std::vector<std::vector<std::vector<double>>> values(out.cells.size(), std::vector<std::vector<double>>(c.measures.size()));
  for (const auto& r : results) {
    CellAggregate& cell = out.cells[r.point.cell];
    ++cell.points;
    ++out.points;
    if (r.failed()) ++cell.failed, ++out.failed;
    if (!r.completed) ++cell.aborted, ++out.aborted;
    for (std::size_t m = 0; m < r.measures.size(); ++m)
      if (r.measures[m]) values[r.point.cell][m].push_back(*r.measures[m]);
  }
  for (std::size_t i = 0; i < out.cells.size(); ++i) {
    for (std::size_t m = 0; m < c.measures.size(); ++m) {
      std::vector<double> v = values[i][m];
      MeasureStats st;
      st.n = v.size();
      if (!v.empty()) {
        double sum = 0;
        for (const double x : v) sum += x;
        st.mean = sum / static_cast<double>(v.size());
        double ss = 0;
        for (const double x : v) ss += (x - st.mean) * (x - st.mean);
        st.sd = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
        std::sort(v.begin(), v.end());
        st.min = v.front();
        st.max = v.back();
        for (const double q : c.quantiles) st.quantiles.push_back(quantile_sorted(v, q));
      }
      out.cells[i].measures.push_back(st);
    }
  }
  if (c.knee) {
    const KneeAxis ax = knee_axis(c);
    const std::size_t m = measure_index(c, c.knee->measure);
    const auto& levels = c.parameters[ax.param].values;
    // Every series: the cells that differ only in the knee parameter.
    for (std::size_t first = 0; first < out.cells.size(); ++first) {
      if ((first / ax.stride) % ax.levels != 0) continue;
      KneeResult k;
      k.series_cell = first;
      k.label = series_label(c, out.cells[first], ax.param);
      const auto level = [&](std::size_t l) { return levels[l].get<double>(); };
      const auto cell_at = [&](std::size_t l) -> const CellAggregate& { return out.cells[first + l * ax.stride]; };
      // A cell with a failed point (or without the measure) counts as "beyond the knee".
      const auto broken = [&](const CellAggregate& cl) { return cl.aborted > 0 || cl.measures[m].n == 0; };
      if (broken(cell_at(0))) {
        k.note = "the run at the lowest level failed: no reference";
        out.knees.push_back(k);
        continue;
      }
      k.reference_value = cell_at(0).measures[m].mean;
      const double limit = c.knee->factor * k.reference_value;
      const std::string& fm = c.measures[m].format;
      for (std::size_t l = 1; l < ax.levels && !k.at; ++l) {
        const CellAggregate &prev = cell_at(l - 1), &cur = cell_at(l);
        if (broken(cur)) {
          k.at = level(l);
          k.note = "the run at " + fmt("%.1f", level(l)) + " failed";
        } else if (cur.measures[m].mean >= limit) {
          // prev < limit <= cur: linear interpolation between the two levels.
          const double a = (limit - prev.measures[m].mean) / (cur.measures[m].mean - prev.measures[m].mean);
          k.at = level(l - 1) + a * (level(l) - level(l - 1));
          k.note = c.knee->measure + " reaches " + fmt("%.3g", c.knee->factor) + " x its value at " + fmt("%.6g", level(0)) +
                   " (" + fmt(fm.c_str(), limit) + ") between " + fmt("%.1f", level(l - 1)) + " and " + fmt("%.1f", level(l));
        }
      }
      if (!k.at)
        k.note = c.knee->measure + " stays below " + fmt("%.3g", c.knee->factor) + " x its value at " + fmt("%.6g", level(0)) +
                 " (" + fmt(fm.c_str(), limit) + ") up to " + fmt("%.1f", level(ax.levels - 1));
      out.knees.push_back(k);
    }
  }
  return out;
}

nlohmann::json campaign_json(const Campaign& c, const std::vector<PointResult>& results, const CampaignSummary& s) {
  nlohmann::json j;
  j["campaign"] = c.name;
  j["file"] = c.file_shown;
  j["scenario"] = c.scenario_shown;
  j["deploy"] = c.deploy_shown;
  j["duration_s"] = c.duration_s ? nlohmann::json(*c.duration_s) : nlohmann::json(nullptr);
  j["seed"] = c.seed;
  j["samples"] = c.samples;
  j["grid_cells"] = c.grid_cells();
  j["parameters"] = nlohmann::json::array();
  for (const auto& p : c.parameters) j["parameters"].push_back({{"name", p.name}, {"path", p.path ? nlohmann::json(*p.path) : nlohmann::json(nullptr)}});
  j["measures"] = nlohmann::json::array();
  for (const auto& m : c.measures)
    j["measures"].push_back({{"name", m.name}, {"from", m.summary_path ? "summary.json: " + *m.summary_path : "expr: " + m.expr->text()}});
  if (c.failed_when) j["failed_when"] = {{"expr", c.failed_when->text()}, {"note", c.failed_when_note}};
  j["quantiles"] = c.quantiles;
  j["points"] = nlohmann::json::array();
  for (const auto& r : results) j["points"].push_back(point_result_json(c, r));
  j["totals"] = {{"points", s.points}, {"failed", s.failed}, {"aborted", s.aborted}};
  j["cells"] = nlohmann::json::array();
  for (const auto& cell : s.cells) {
    nlohmann::json x = {{"cell", cell.cell}, {"points", cell.points}, {"failed", cell.failed}, {"aborted", cell.aborted},
                        {"failure_fraction", cell.points ? nlohmann::json(double(cell.failed) / double(cell.points)) : nlohmann::json(nullptr)}};
    x["grid"] = nlohmann::json::object();
    std::size_t gi = 0;
    for (const auto& p : c.parameters)
      if (p.grid()) x["grid"][p.name] = cell.grid_values[gi++];
    x["measures"] = nlohmann::json::object();
    for (std::size_t m = 0; m < c.measures.size(); ++m) {
      const MeasureStats& st = cell.measures[m];
      nlohmann::json q = nlohmann::json::array();
      for (const double v : st.quantiles) q.push_back(num_or_null(v));
      x["measures"][c.measures[m].name] =
          st.n ? nlohmann::json{{"n", st.n}, {"mean", st.mean}, {"sd", st.sd}, {"min", st.min}, {"max", st.max}, {"quantiles", q}}
               : nlohmann::json{{"n", 0}};
    }
    j["cells"].push_back(x);
  }
  if (c.knee) {
    j["knee"] = {{"along", c.knee->along}, {"unit", c.knee->unit}, {"measure", c.knee->measure}, {"factor", c.knee->factor}, {"note", c.knee->note},
                 {"series", nlohmann::json::array()}};
    const KneeAxis ax = knee_axis(c);
    for (const auto& k : s.knees) {
      // The series' values of the other grid parameters (what tells the series apart).
      nlohmann::json grid = nlohmann::json::object();
      std::size_t gi = 0;
      for (std::size_t p = 0; p < c.parameters.size(); ++p) {
        if (!c.parameters[p].grid()) continue;
        if (p != ax.param) grid[c.parameters[p].name] = s.cells[k.series_cell].grid_values[gi];
        ++gi;
      }
      j["knee"]["series"].push_back({{"label", k.label}, {"grid", grid}, {"reference_value", k.reference_value},
                                     {"at", k.at ? nlohmann::json(*k.at) : nlohmann::json(nullptr)}, {"note", k.note}});
    }
  }
  return j;
}

std::string campaign_markdown(const Campaign& c, const std::vector<PointResult>& results, const CampaignSummary& s) {
  std::ostringstream o;
  o << "# Campaign " << c.name << "\n\n";
  if (!c.description.empty()) o << c.description << "\n\n";
  o << "Generated by `tandem campaign " << c.file_shown << "` (or `tandem campaign collect`) from " << results.size()
    << " points of " << c.scenario_shown << (c.duration_s ? " (" + fmt("%g", *c.duration_s) + " s each)" : std::string())
    << ": " << c.grid_cells() << " grid cell(s) x " << c.samples << " sample(s), campaign seed " << c.seed << ".";
  if (c.failed_when)
    o << " A point fails when its run aborted or `" << c.failed_when->text() << "`"
      << (c.failed_when_note.empty() ? "" : " (" + c.failed_when_note + ")") << ".";
  o << "\n\n";
  const auto grid = grid_indices(c);
  const auto cell_cols = [&](const CellAggregate& cell) {
    std::string t;
    for (std::size_t g = 0; g < grid.size(); ++g) t += "| " + show_value(c.parameters[grid[g]], cell.grid_values[g]) + " ";
    return t;
  };
  std::string head, rule;
  for (const std::size_t k : grid) head += "| " + c.parameters[k].name + " ", rule += "|---";
  if (c.samples == 1) {
    // One point per cell: the points themselves.
    o << head;
    for (const auto& m : c.measures) o << "| " << m.name << " ";
    o << "|\n" << rule;
    for (std::size_t m = 0; m < c.measures.size(); ++m) o << "|---:";
    o << "|\n";
    for (const auto& r : results) {
      o << cell_cols(s.cells[r.point.cell]);
      if (!r.completed) {
        o << "| failed: " << r.failure;
        for (std::size_t m = 1; m < c.measures.size(); ++m) o << " |";
        o << " |\n";
        continue;
      }
      for (std::size_t m = 0; m < c.measures.size(); ++m)
        o << "| " << (r.measures[m] ? fmt(c.measures[m].format.c_str(), *r.measures[m]) : std::string("-")) << " ";
      o << "|" << (r.predicate_failed ? " failed" : "") << "\n";
    }
  } else if (s.cells.size() == 1) {
    // One cell of several samples: one row per measure.
    const CellAggregate& cell = s.cells[0];
    o << "| measure | n | mean | sd | min |";
    for (const double q : c.quantiles) o << " q" << fmt("%g", q * 100) << " |";
    o << " max |\n|---|---:|---:|---:|---:|";
    for (std::size_t q = 0; q < c.quantiles.size(); ++q) o << "---:|";
    o << "---:|\n";
    for (std::size_t m = 0; m < c.measures.size(); ++m) {
      const MeasureStats& st = cell.measures[m];
      const char* f = c.measures[m].format.c_str();
      o << "| " << c.measures[m].name << " | " << st.n << " | ";
      if (st.n == 0) {
        o << "- | - | - |";
        for (std::size_t q = 0; q < c.quantiles.size(); ++q) o << " - |";
        o << " - |\n";
        continue;
      }
      o << fmt(f, st.mean) << " | " << fmt(f, st.sd) << " | " << fmt(f, st.min) << " |";
      for (const double q : st.quantiles) o << " " << fmt(f, q) << " |";
      o << " " << fmt(f, st.max) << " |\n";
    }
    o << "\nFailed: " << cell.failed << " of " << cell.points << " points ("
      << (cell.points ? fmt("%.1f", 100.0 * cell.failed / cell.points) : std::string("-")) << " %).\n";
  } else {
    // Several samples per cell: each measure's distribution over the cell.
    o << head << "| points | failed ";
    for (const auto& m : c.measures) {
      o << "| " << m.name << " mean ± sd ";
      for (const double q : c.quantiles) o << "| q" << fmt("%g", q * 100) << " ";
    }
    o << "|\n" << rule << "|---:|---:";
    for (std::size_t m = 0; m < c.measures.size() * (1 + c.quantiles.size()); ++m) o << "|---:";
    o << "|\n";
    for (const auto& cell : s.cells) {
      o << cell_cols(cell) << "| " << cell.points << " | " << cell.failed << " ("
        << (cell.points ? fmt("%.1f", 100.0 * cell.failed / cell.points) : std::string("-")) << " %) ";
      for (std::size_t m = 0; m < c.measures.size(); ++m) {
        const MeasureStats& st = cell.measures[m];
        const char* f = c.measures[m].format.c_str();
        if (st.n == 0) {
          o << "| - ";
          for (std::size_t q = 0; q < c.quantiles.size(); ++q) o << "| - ";
          continue;
        }
        o << "| " << fmt(f, st.mean) << " ± " << fmt(f, st.sd) << (st.n < cell.points ? " (n=" + std::to_string(st.n) + ")" : "") << " ";
        for (const double q : st.quantiles) o << "| " << fmt(f, q) << " ";
      }
      o << "|\n";
    }
  }
  o << "\n";
  o << "Points: " << s.points << ", failed: " << s.failed << " (" << s.aborted << " aborted or without a result).\n";
  std::size_t listed = 0;
  for (const auto& r : results) {
    if (!r.failed()) continue;
    if (listed++ == 0) o << "\nFailed points:\n";
    if (listed > 50) {
      o << "- ... (" << s.failed - 50 << " more in campaign.json)\n";
      break;
    }
    o << "- " << r.point.name << " (index " << r.point.index << "): "
      << (r.completed ? "`" + c.failed_when->text() + "`" : r.failure) << ";";
    for (std::size_t k = 0; k < c.parameters.size(); ++k) o << " " << c.parameters[k].name << " " << show_value(c.parameters[k], r.point.values[k]);
    o << "\n";
  }
  if (c.knee) {
    o << "\n";
    for (const auto& k : s.knees)
      o << "- **" << k.label << "**: knee " << (k.at ? "at " + fmt("%.1f", *k.at) + " " + c.knee->unit : std::string("not reached"))
        << " (" << k.note << (c.knee->note.empty() ? "" : "; " + c.knee->note) << ").\n";
  }
  return o.str();
}

std::string campaign_svg(const Campaign& c, const std::vector<PointResult>& results, const CampaignSummary& s) {
  (void)results;
  if (!c.plot_measure || !c.knee) {
    // Without a knee parameter to plot against: a histogram of the plotted (or first) measure.
    const std::size_t m = c.plot_measure ? measure_index(c, *c.plot_measure) : 0;
    std::vector<double> v;
    for (const auto& r : results)
      if (r.measures.size() > m && r.measures[m]) v.push_back(*r.measures[m]);
    const double W = 720, H = 400, L = 60, R = 20, T = 40, B = 50;
    std::ostringstream o;
    o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    o << "<text x=\"" << W / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"14\">" << c.name << ": histogram of "
      << c.measures[m].name << " over " << v.size() << " points</text>\n";
    if (!v.empty()) {
      const double lo = *std::min_element(v.begin(), v.end()), hi = *std::max_element(v.begin(), v.end());
      const int bins = 20;
      std::vector<int> count(bins, 0);
      for (const double x : v) count[std::min(bins - 1, hi > lo ? static_cast<int>((x - lo) / (hi - lo) * bins) : 0)]++;
      const int top = *std::max_element(count.begin(), count.end());
      const double bw = (W - L - R) / bins;
      for (int b = 0; b < bins; ++b) {
        const double h = (H - T - B) * count[b] / std::max(1, top);
        o << "<rect x=\"" << L + b * bw << "\" y=\"" << H - B - h << "\" width=\"" << bw - 1 << "\" height=\"" << h
          << "\" fill=\"#1f77b4\"/>\n";
      }
      o << "<text x=\"" << L << "\" y=\"" << H - B + 16 << "\">" << fmt("%.4g", lo) << "</text>\n";
      o << "<text x=\"" << W - R << "\" y=\"" << H - B + 16 << "\" text-anchor=\"end\">" << fmt("%.4g", hi) << "</text>\n";
      o << "<text x=\"" << L - 6 << "\" y=\"" << T + 4 << "\" text-anchor=\"end\">" << top << "</text>\n";
    }
    o << "<line x1=\"" << L << "\" y1=\"" << H - B << "\" x2=\"" << W - R << "\" y2=\"" << H - B << "\" stroke=\"black\"/>\n";
    o << "<text x=\"" << (L + W - R) / 2 << "\" y=\"" << H - 15 << "\" text-anchor=\"middle\">" << c.measures[m].name << "</text>\n";
    o << "</svg>\n";
    return o.str();
  }
  // The plotted measure (cell mean) against the knee parameter, one line per series.
  const KneeAxis ax = knee_axis(c);
  const std::size_t m = measure_index(c, *c.plot_measure);
  const auto& levels = c.parameters[ax.param].values;
  const double x_lo = levels.front().get<double>(), x_hi = std::max(levels.back().get<double>(), x_lo + 1e-9);
  const double W = 720, H = 440, L = 70, R = 20, T = 40, B = 60;
  double lo = 1e300, hi = -1e300;
  for (const auto& cell : s.cells)
    if (cell.measures[m].n && (!c.plot_log_y || cell.measures[m].mean > 0))
      lo = std::min(lo, cell.measures[m].mean), hi = std::max(hi, cell.measures[m].mean);
  if (hi < lo) lo = c.plot_log_y ? 0.1 : 0.0, hi = 1.0;
  int d_lo = 0, d_hi = 1;
  if (c.plot_log_y) {
    d_lo = static_cast<int>(std::floor(std::log10(lo)));
    d_hi = std::max(d_lo + 1, static_cast<int>(std::ceil(std::log10(hi))));
  } else if (hi == lo) {
    hi = lo + 1;
  }
  const auto X = [&](double x) { return L + (W - L - R) * (x - x_lo) / (x_hi - x_lo); };
  const auto Y = [&](double v) {
    if (c.plot_log_y) return H - B - (H - T - B) * (std::log10(std::max(v, 1e-12)) - d_lo) / (d_hi - d_lo);
    return H - B - (H - T - B) * (v - lo) / (hi - lo);
  };
  const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"};
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"" << W / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"14\">" << c.name << ": " << c.measures[m].name
    << " against " << c.knee->along << "</text>\n";
  o << "<line x1=\"" << L << "\" y1=\"" << H - B << "\" x2=\"" << W - R << "\" y2=\"" << H - B << "\" stroke=\"black\"/>\n";
  o << "<line x1=\"" << L << "\" y1=\"" << T << "\" x2=\"" << L << "\" y2=\"" << H - B << "\" stroke=\"black\"/>\n";
  for (const auto& lv : levels)
    o << "<text x=\"" << X(lv.get<double>()) << "\" y=\"" << H - B + 16 << "\" text-anchor=\"middle\">" << fmt("%g", lv.get<double>())
      << "</text>\n";
  if (c.plot_log_y) {
    for (int e = d_lo; e <= d_hi; ++e) {
      const double v = std::pow(10.0, e);
      o << "<text x=\"" << L - 6 << "\" y=\"" << Y(v) + 4 << "\" text-anchor=\"end\">" << fmt("%g", v) << "</text>\n";
      o << "<line x1=\"" << L << "\" y1=\"" << Y(v) << "\" x2=\"" << W - R << "\" y2=\"" << Y(v) << "\" stroke=\"#ddd\"/>\n";
    }
  } else {
    for (int t = 0; t <= 4; ++t) {
      const double v = lo + (hi - lo) * t / 4;
      o << "<text x=\"" << L - 6 << "\" y=\"" << Y(v) + 4 << "\" text-anchor=\"end\">" << fmt("%.3g", v) << "</text>\n";
    }
  }
  o << "<text x=\"" << (L + W - R) / 2 << "\" y=\"" << H - 20 << "\" text-anchor=\"middle\">" << c.knee->along << " [" << c.knee->unit << "]</text>\n";
  o << "<text transform=\"translate(18," << (T + H - B) / 2 << ") rotate(-90)\" text-anchor=\"middle\">" << c.measures[m].name
    << (c.plot_log_y ? " (log scale)" : "") << "</text>\n";
  if (c.knee->reference && *c.knee->reference >= x_lo && *c.knee->reference <= x_hi)
    o << "<line x1=\"" << X(*c.knee->reference) << "\" y1=\"" << T << "\" x2=\"" << X(*c.knee->reference) << "\" y2=\"" << H - B
      << "\" stroke=\"gray\" stroke-dasharray=\"6,4\"/><text x=\"" << X(*c.knee->reference) + 4 << "\" y=\"" << T + 12
      << "\" fill=\"gray\">" << c.knee->note << "</text>\n";
  for (std::size_t si = 0; si < s.knees.size(); ++si) {
    const KneeResult& k = s.knees[si];
    const char* col = colours[si % 5];
    std::ostringstream pts;
    for (std::size_t l = 0; l < ax.levels; ++l) {
      const CellAggregate& cell = s.cells[k.series_cell + l * ax.stride];
      const double x = levels[l].get<double>();
      if (cell.measures[m].n == 0) {
        o << "<text x=\"" << X(x) << "\" y=\"" << T + 30 + 14 * si << "\" fill=\"" << col << "\" text-anchor=\"middle\">failed</text>\n";
        continue;
      }
      pts << X(x) << "," << Y(cell.measures[m].mean) << " ";
      o << "<circle cx=\"" << X(x) << "\" cy=\"" << Y(cell.measures[m].mean) << "\" r=\"3.5\" fill=\"" << col << "\"/>\n";
    }
    o << "<polyline fill=\"none\" stroke=\"" << col << "\" stroke-width=\"2\" points=\"" << pts.str() << "\"/>\n";
    if (k.at)
      o << "<line x1=\"" << X(*k.at) << "\" y1=\"" << T << "\" x2=\"" << X(*k.at) << "\" y2=\"" << H - B << "\" stroke=\"" << col
        << "\" stroke-dasharray=\"2,3\"/>\n";
    o << "<rect x=\"" << L + 12 << "\" y=\"" << T + 8 + 16 * si << "\" width=\"12\" height=\"3\" fill=\"" << col << "\"/>"
      << "<text x=\"" << L + 30 << "\" y=\"" << T + 13 + 16 * si << "\">" << k.label
      << (k.at ? " (knee " + fmt("%.1f", *k.at) + ")" : std::string(" (no knee)")) << "</text>\n";
  }
  o << "</svg>\n";
  return o.str();
}

}  // namespace tandem::scenario
