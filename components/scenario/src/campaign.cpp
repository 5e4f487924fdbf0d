// The campaign file, its points and their per-point results (campaign.hpp).
#include "tandem/scenario/campaign.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <regex>

#include "tandem/common/json_reader.hpp"
#include "tandem/scenario/scenario.hpp"

namespace tandem::scenario {

namespace fs = std::filesystem;
using config::ConfigError;
using config::JsonReader;

namespace {

bool is_identifier(const std::string& s) { return std::regex_match(s, std::regex("[A-Za-z_][A-Za-z0-9_]*")); }

/// splitmix64: the generator of the draws and the seed derivation (portable, unlike the
/// standard library's distributions).
uint64_t splitmix64(uint64_t& state) {
  uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
/// Uniform in [0, 1) with 53 random bits.
double unit(uint64_t& state) { return static_cast<double>(splitmix64(state) >> 11) * 0x1.0p-53; }
/// Standard normal (Box-Muller, one of the pair: every draw takes two uniforms).
double std_normal(uint64_t& state) {
  const double u1 = 1.0 - unit(state), u2 = unit(state);  // u1 in (0, 1]
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

std::vector<std::string> names_of(const Campaign& c) {
  std::vector<std::string> n;
  for (const auto& p : c.parameters) n.push_back(p.name);
  n.push_back("seed");
  return n;
}

/// Compiles every "=expression" string of a set value (to check it before any run).
void check_expressions(const nlohmann::json& v, const std::vector<std::string>& names, JsonReader& at) {
  if (v.is_string()) {
    const std::string s = v.get<std::string>();
    if (!s.empty() && s[0] == '=') {
      try {
        Expression::parse(s.substr(1), names);
      } catch (const std::invalid_argument& e) {
        at.fail(e.what());
      }
    }
  } else if (v.is_array()) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      JsonReader sub = at.element(i);
      check_expressions(v[i], names, sub);
    }
  } else if (v.is_object()) {
    for (auto it = v.begin(); it != v.end(); ++it) {
      JsonReader sub = at.child(it.key());
      check_expressions(it.value(), names, sub);
    }
  }
}

nlohmann::json evaluate(const nlohmann::json& v, const std::map<std::string, double>& vars) {
  if (v.is_string()) {
    const std::string s = v.get<std::string>();
    if (!s.empty() && s[0] == '=') return Expression::parse(s.substr(1), [&] {
                                             std::vector<std::string> n;
                                             for (const auto& [k, x] : vars) n.push_back(k);
                                             return n;
                                           }()).eval(vars);
    return v;
  }
  if (v.is_array()) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& x : v) out.push_back(evaluate(x, vars));
    return out;
  }
  if (v.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (auto it = v.begin(); it != v.end(); ++it) out[it.key()] = evaluate(it.value(), vars);
    return out;
  }
  return v;
}

CampaignParameter read_parameter(JsonReader p, const Campaign& c) {
  CampaignParameter q;
  if (p.has("path")) q.path = p.string("path");
  if (p.has("name")) q.name = p.string("name");
  else if (q.path) q.name = std::regex_replace(*q.path, std::regex("\\."), "_");
  else p.fail("expected a \"path\" (a scenario path, as --set takes), a \"name\" (for set expressions), or both");
  if (!is_identifier(q.name)) p.fail_key(q.path && !p.has("name") ? "path" : "name",
                                         "the name \"" + q.name + "\" must be an identifier (letters, digits, '_'): give a \"name\"");
  if (q.name == "seed" || q.name == "pi") p.fail_key("name", "\"" + q.name + "\" is reserved");
  for (const auto& o : c.parameters)
    if (o.name == q.name) p.fail_key("name", "a parameter named \"" + q.name + "\" is there already");
  int kinds = 0;
  for (const char* k : {"values", "linspace", "uniform", "normal", "lognormal", "choice"}) kinds += p.has(k) ? 1 : 0;
  if (kinds != 1) p.fail("expected exactly one of values, linspace, uniform, normal, lognormal, choice");
  if (p.has("values") || p.has("choice")) {
    const bool grid = p.has("values");
    q.kind = grid ? ParameterKind::Values : ParameterKind::Choice;
    auto v = p.child(grid ? "values" : "choice");
    if (v.array_size() < 1) v.fail("expected at least one value");
    for (std::size_t i = 0; i < v.array_size(); ++i) q.values.push_back(v.element(i).json());
    if (grid && p.has("labels")) {
      q.labels = p.strings("labels");
      if (q.labels.size() != q.values.size()) p.fail_key("labels", "expected one label per value");
    }
  } else if (p.has("linspace")) {
    q.kind = ParameterKind::Linspace;
    auto l = p.child("linspace");
    if (l.array_size() != 3) l.fail("expected [start, stop, count]");
    const double a = l.element(0).as_number_in(-1e300, 1e300), b = l.element(1).as_number_in(-1e300, 1e300);
    const double n = l.element(2).as_number_in(1, 100000);
    if (n != std::floor(n)) l.element(2).fail("expected an integer count");
    for (int i = 0; i < static_cast<int>(n); ++i) q.values.push_back(n == 1 ? a : a + (b - a) * i / (n - 1));
  } else {
    const char* k = p.has("uniform") ? "uniform" : p.has("normal") ? "normal" : "lognormal";
    q.kind = p.has("uniform") ? ParameterKind::Uniform : p.has("normal") ? ParameterKind::Normal : ParameterKind::Lognormal;
    const auto v = p.numbers(k, 2);
    q.a = v[0];
    q.b = v[1];
    if (q.kind == ParameterKind::Uniform && !(q.b > q.a)) p.fail_key(k, "expected [low, high] with high > low");
    if (q.kind != ParameterKind::Uniform && !(q.b >= 0)) p.fail_key(k, "expected [mean, standard deviation >= 0]");
  }
  p.done();
  return q;
}

std::string point_name(std::size_t index, std::size_t count) {
  // At least 4 digits, more when the campaign has more points: names sort in index order.
  const std::size_t width = std::max<std::size_t>(4, std::to_string(count > 0 ? count - 1 : 0).size());
  const std::string digits = std::to_string(index);
  return "p" + std::string(width > digits.size() ? width - digits.size() : 0, '0') + digits;
}

}  // namespace

std::size_t Campaign::grid_cells() const {
  std::size_t n = 1;
  for (const auto& p : parameters)
    if (p.grid()) n *= p.values.size();
  return n;
}

Campaign load_campaign(const std::string& path, const CampaignOverrides& o) {
  const nlohmann::json j = config::read_json_file(path);
  JsonReader r(j, path);
  Campaign c;
  c.file = path;
  const fs::path dir = fs::path(path).parent_path();
  c.name = r.string("name");
  if (c.name.empty() || c.name.find('/') != std::string::npos) r.fail_key("name", "expected a non-empty name without '/'");
  c.description = r.string("description", "");
  c.scenario_path = (dir / r.string("scenario")).lexically_normal().string();
  if (!fs::is_regular_file(c.scenario_path)) r.fail_key("scenario", "no such file: " + c.scenario_path);
  c.deploy_path = (dir / r.string("deploy")).lexically_normal().string();
  if (!fs::is_regular_file(c.deploy_path)) r.fail_key("deploy", "no such file: " + c.deploy_path);
  if (r.has("duration_s")) c.duration_s = r.number_in("duration_s", 0.001, 86400.0);
  if (o.duration_s) c.duration_s = *o.duration_s;
  c.dds = r.one_of("dds", {"local", "cyclonedds", "fastdds"}, "local");
  if (r.has("domain_base")) c.domain_base = static_cast<uint32_t>(r.integer_in("domain_base", 0, 232));
  if (r.has("workers")) c.workers = static_cast<uint32_t>(r.integer_in("workers", 1, 64));
  c.run_timeout_s = r.number_in("run_timeout_s", 1.0, 86400.0, 1800.0);
  if (r.has("seed")) c.seed = static_cast<uint64_t>(r.integer_in("seed", 0, INT64_MAX));
  if (r.has("point_seed_path")) c.point_seed_path = r.string("point_seed_path");
  if (r.has("overrides")) c.overrides = r.strings("overrides");
  {
    auto ps = r.child("parameters");
    if (ps.array_size() < 1) ps.fail("expected at least one parameter");
    for (std::size_t i = 0; i < ps.array_size(); ++i) c.parameters.push_back(read_parameter(ps.element(i), c));
  }
  bool random = false;
  for (const auto& p : c.parameters) random = random || !p.grid();
  if (r.has("samples")) c.samples = static_cast<std::size_t>(r.integer_in("samples", 1, 10'000'000));
  else if (random) r.fail_key("samples", "missing (the campaign has distributions: how many points per grid cell?)");
  if (o.samples) c.samples = *o.samples;
  if (c.samples < 1) throw ConfigError(path + ": --samples must be at least 1");
  if (r.has("set")) {
    auto s = r.child("set");
    if (!s.json().is_object()) s.fail("expected an object {\"scenario.path\": value}");
    const auto names = names_of(c);
    for (auto it = s.json().begin(); it != s.json().end(); ++it) {
      auto v = s.child(it.key());
      check_expressions(it.value(), names, v);
      c.sets.push_back({it.key(), it.value()});
    }
  }
  {
    auto ms = r.child("measures");
    if (ms.array_size() < 1) ms.fail("expected at least one measure");
    std::vector<std::string> known;
    for (std::size_t i = 0; i < ms.array_size(); ++i) {
      auto m = ms.element(i);
      CampaignMeasure cm;
      cm.name = m.string("name");
      if (!is_identifier(cm.name)) m.fail_key("name", "expected an identifier (letters, digits, '_')");
      for (const auto& k : known)
        if (k == cm.name) m.fail_key("name", "a measure named \"" + cm.name + "\" is there already");
      if (m.has("summary") == m.has("expr")) m.fail("expected either \"summary\" (a path in summary.json) or \"expr\"");
      if (m.has("summary")) cm.summary_path = m.string("summary");
      if (m.has("expr")) {
        try {
          cm.expr = Expression::parse(m.string("expr"), known);
        } catch (const std::invalid_argument& e) {
          m.fail_key("expr", e.what());
        }
      }
      cm.format = m.string("format", "%.4g");
      if (!std::regex_match(cm.format, std::regex("%\\.[0-9][fge]"))) m.fail_key("format", "expected %.<digit>f, g or e");
      m.done();
      known.push_back(cm.name);
      c.measures.push_back(cm);
    }
  }
  if (r.has("quantiles")) {
    auto q = r.child("quantiles");
    c.quantiles.clear();
    for (std::size_t i = 0; i < q.array_size(); ++i) c.quantiles.push_back(q.element(i).as_number_in(0.0, 1.0));
  }
  std::vector<std::string> measure_names;
  for (const auto& m : c.measures) measure_names.push_back(m.name);
  if (r.has("failed_when")) {
    auto f = r.child("failed_when");
    try {
      c.failed_when = Expression::parse(f.string("expr"), measure_names);
    } catch (const std::invalid_argument& e) {
      f.fail_key("expr", e.what());
    }
    c.failed_when_note = f.string("note", "");
    f.done();
  }
  if (r.has("knee")) {
    auto k = r.child("knee");
    CampaignKnee ck;
    ck.along = k.string("along");
    bool found = false;
    for (const auto& p : c.parameters) found = found || (p.name == ck.along && p.grid());
    if (!found) k.fail_key("along", "expected the name of a grid parameter (values or linspace)");
    ck.measure = k.string("measure");
    if (std::find(measure_names.begin(), measure_names.end(), ck.measure) == measure_names.end())
      k.fail_key("measure", "expected the name of a measure");
    ck.factor = k.number_in("factor", 1.0, 1e6, 2.0);
    ck.unit = k.string("unit", ck.along);
    ck.note = k.string("note", "");
    if (k.has("reference")) ck.reference = k.number("reference");
    k.done();
    c.knee = ck;
  }
  if (r.has("plot")) {
    auto p = r.child("plot");
    c.plot_measure = p.string("measure");
    if (std::find(measure_names.begin(), measure_names.end(), *c.plot_measure) == measure_names.end())
      p.fail_key("measure", "expected the name of a measure");
    c.plot_log_y = p.boolean("log_y", false);
    p.done();
  }
  r.done();
  set_display_paths(c, path);
  if (c.dds != "local" && c.domain_base + c.point_count() - 1 > 232)
    throw ConfigError(path + ": $.domain_base: the points' domains (one each) would exceed 232");
  return c;
}

void set_display_paths(Campaign& c, const std::string& given) {
  const fs::path loaded_dir = fs::path(c.file).parent_path(), shown_dir = fs::path(given).parent_path();
  const auto shown = [&](const std::string& p) {
    const fs::path rel = fs::path(p).lexically_relative(loaded_dir);
    return rel.empty() ? p : (shown_dir / rel).lexically_normal().string();
  };
  c.file_shown = given;
  c.scenario_shown = shown(c.scenario_path);
  c.deploy_shown = shown(c.deploy_path);
}

nlohmann::json campaign_base_config(const Campaign& c) {
  const nlohmann::json base = load_scenario(c.scenario_path, c.overrides, c.duration_s).effective;
  // Every path must be there before any run starts: a typo must not cost a cluster's night.
  auto check = [&](const std::string& dotted, const std::string& where) {
    nlohmann::json copy = base;
    try {
      set_path(copy, dotted, nullptr, c.scenario_path);
    } catch (const ConfigError& e) {
      throw ConfigError(c.file + ": " + where + ": " + e.what());
    }
  };
  for (std::size_t i = 0; i < c.parameters.size(); ++i)
    if (c.parameters[i].path) check(*c.parameters[i].path, "$.parameters[" + std::to_string(i) + "].path");
  for (const auto& s : c.sets) check(s.path, "$.set." + s.path);
  if (c.point_seed_path) check(*c.point_seed_path, "$.point_seed_path");
  return base;
}

uint64_t point_seed(uint64_t campaign_seed, std::size_t index) {
  uint64_t s = campaign_seed ^ (0xD1B54A32D192ED03ull * (static_cast<uint64_t>(index) + 1));
  return splitmix64(s) >> 1;
}

CampaignPoint campaign_point(const Campaign& c, std::size_t index) {
  if (index >= c.point_count())
    throw ConfigError(c.file + ": point " + std::to_string(index) + " does not exist (the campaign has " +
                      std::to_string(c.point_count()) + ")");
  CampaignPoint p;
  p.index = index;
  p.cell = index / c.samples;
  p.sample = index % c.samples;
  p.seed = point_seed(c.seed, index);
  p.name = point_name(index, c.point_count());
  p.values.resize(c.parameters.size());
  // Grid: the first grid parameter varies slowest.
  std::size_t rest = p.cell;
  for (std::size_t k = c.parameters.size(); k-- > 0;) {
    const auto& q = c.parameters[k];
    if (!q.grid()) continue;
    p.values[k] = q.values[rest % q.values.size()];
    rest /= q.values.size();
  }
  uint64_t rng = p.seed;
  for (std::size_t k = 0; k < c.parameters.size(); ++k) {
    const auto& q = c.parameters[k];
    switch (q.kind) {
      case ParameterKind::Values:
      case ParameterKind::Linspace:
        break;
      case ParameterKind::Uniform:
        p.values[k] = q.a + (q.b - q.a) * unit(rng);
        break;
      case ParameterKind::Normal:
        p.values[k] = q.a + q.b * std_normal(rng);
        break;
      case ParameterKind::Lognormal:
        p.values[k] = std::exp(q.a + q.b * std_normal(rng));
        break;
      case ParameterKind::Choice:
        p.values[k] = q.values[std::min(q.values.size() - 1, static_cast<std::size_t>(unit(rng) * q.values.size()))];
        break;
    }
  }
  return p;
}

std::vector<CampaignPoint> campaign_points(const Campaign& c) {
  std::vector<CampaignPoint> v;
  for (std::size_t i = 0; i < c.point_count(); ++i) v.push_back(campaign_point(c, i));
  return v;
}

std::map<std::string, double> point_variables(const Campaign& c, const CampaignPoint& p) {
  std::map<std::string, double> v;
  for (std::size_t k = 0; k < c.parameters.size(); ++k)
    if (p.values[k].is_number()) v[c.parameters[k].name] = p.values[k].get<double>();
  v["seed"] = static_cast<double>(p.seed);
  return v;
}

nlohmann::json campaign_point_config(const Campaign& c, const nlohmann::json& base, const CampaignPoint& p) {
  nlohmann::json e = base;
  const auto vars = point_variables(c, p);
  try {
    for (std::size_t k = 0; k < c.parameters.size(); ++k)
      if (c.parameters[k].path) set_path(e, *c.parameters[k].path, p.values[k], c.scenario_path);
    for (const auto& s : c.sets) set_path(e, s.path, evaluate(s.value, vars), c.scenario_path);
    if (c.point_seed_path) set_path(e, *c.point_seed_path, p.seed, c.scenario_path);
  } catch (const ConfigError& x) {
    throw ConfigError(c.file + ": point " + std::to_string(p.index) + ": " + x.what());
  }
  e["name"] = c.name + "-" + p.name;
  std::string d = "campaign " + c.name + ", point " + std::to_string(p.index) + ":";
  for (std::size_t k = 0; k < c.parameters.size(); ++k) d += " " + c.parameters[k].name + "=" + p.values[k].dump();
  e["description"] = d;
  return e;
}

namespace {
/// The value at a dotted path; nullptr if the path is not there. Below a null (a figure the
/// summary could not compute, e.g. "after 20 s" of a shorter run) the value is null: missing.
const nlohmann::json* at_path(const nlohmann::json& j, const std::string& dotted) {
  static const nlohmann::json null_value;
  const nlohmann::json* n = &j;
  std::size_t start = 0;
  for (;;) {
    const std::size_t dot = dotted.find('.', start);
    const std::string part = dotted.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (n->is_object()) {
      if (!n->contains(part)) return nullptr;
      n = &(*n)[part];
    } else if (n->is_array()) {
      std::size_t idx = 0;
      try {
        idx = std::stoul(part);
      } catch (...) {
        return nullptr;
      }
      if (idx >= n->size()) return nullptr;
      n = &(*n)[idx];
    } else {
      return n->is_null() ? &null_value : nullptr;
    }
    if (dot == std::string::npos) return n;
    start = dot + 1;
  }
}
}  // namespace

PointResult point_result_from_summary(const Campaign& c, const CampaignPoint& p, const nlohmann::json& s) {
  PointResult r;
  r.point = p;
  const std::string exit = s.is_object() ? s.value("exit", std::string("?")) : "?";
  if (exit != "done") throw std::runtime_error("the run was aborted (summary.json says exit \"" + exit + "\")");
  std::map<std::string, double> vars;
  for (const auto& m : c.measures) {
    std::optional<double> v;
    if (m.summary_path) {
      const nlohmann::json* x = at_path(s, *m.summary_path);
      if (!x) throw std::runtime_error("summary.json has no " + *m.summary_path + " (measure " + m.name + ")");
      if (x->is_number()) v = x->get<double>();
      else if (x->is_boolean()) v = x->get<bool>() ? 1.0 : 0.0;
      else if (!x->is_null()) throw std::runtime_error("summary.json: " + *m.summary_path + " is not a number (measure " + m.name + ")");
    } else {
      const double e = m.expr->eval(vars);
      if (std::isfinite(e)) v = e;
    }
    if (v) vars[m.name] = *v;
    r.measures.push_back(v);
  }
  r.completed = true;
  r.final_digest = s.value("final_digest", std::string());
  if (c.failed_when) r.predicate_failed = c.failed_when->eval(vars) != 0.0;
  return r;
}

PointResult point_result_failed(const CampaignPoint& p, const std::string& why) {
  PointResult r;
  r.point = p;
  r.failure = why;
  return r;
}

nlohmann::json point_result_json(const Campaign& c, const PointResult& r) {
  nlohmann::json j;
  j["index"] = r.point.index;
  j["name"] = r.point.name;
  j["seed"] = r.point.seed;
  j["parameters"] = nlohmann::json::object();
  for (std::size_t k = 0; k < c.parameters.size(); ++k) j["parameters"][c.parameters[k].name] = r.point.values[k];
  j["completed"] = r.completed;
  if (!r.completed) j["failure"] = r.failure;
  j["failed"] = r.failed();
  j["measures"] = nlohmann::json::object();
  // Every measure, null where missing (all of them for a point without a completed run).
  for (std::size_t m = 0; m < c.measures.size(); ++m)
    j["measures"][c.measures[m].name] =
        m < r.measures.size() && r.measures[m] ? nlohmann::json(*r.measures[m]) : nlohmann::json(nullptr);
  j["final_digest"] = r.final_digest;
  return j;
}

PointResult point_result_from_json(const Campaign& c, const CampaignPoint& p, const nlohmann::json& j) {
  // The point's identity must be this campaign's: a results directory of another campaign (or
  // of this one with other samples) must not be tabulated as this one.
  if (j.value("index", std::size_t(-1)) != p.index || j.value("seed", uint64_t(0)) != p.seed)
    throw std::runtime_error("point.json is of another point or campaign (index or seed differ)");
  for (std::size_t k = 0; k < c.parameters.size(); ++k)
    if (j.at("parameters").at(c.parameters[k].name) != p.values[k])
      throw std::runtime_error("point.json has other parameter values than the campaign's point " + std::to_string(p.index));
  PointResult r;
  r.point = p;
  r.completed = j.at("completed").get<bool>();
  r.failure = j.value("failure", std::string());
  r.final_digest = j.value("final_digest", std::string());
  std::map<std::string, double> vars;
  for (const auto& m : c.measures) {
    const auto& ms = j.at("measures");
    if (!ms.contains(m.name)) throw std::runtime_error("point.json has no measure " + m.name + " (of another campaign file?)");
    const auto& v = ms.at(m.name);
    r.measures.push_back(v.is_null() ? std::nullopt : std::optional<double>(v.get<double>()));
    if (!v.is_null()) vars[m.name] = v.get<double>();
  }
  if (r.completed && c.failed_when) r.predicate_failed = c.failed_when->eval(vars) != 0.0;
  return r;
}

}  // namespace tandem::scenario
