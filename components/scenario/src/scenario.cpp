#include "tandem/scenario/scenario.hpp"

#include <cmath>
#include <filesystem>

#include "tandem/cable/cable_params.hpp"
#include "tandem/common/json_reader.hpp"
#include "tandem/controller/controller_params.hpp"
#include "tandem/helicopter/adaptation.hpp"
#include "tandem/helicopter/params.hpp"
#include "tandem/common/digest.hpp"
#include "blocks.hpp"

namespace tandem::scenario {

namespace fs = std::filesystem;
using config::ConfigError;
using config::JsonReader;

namespace {

Eigen::Vector3d vec3(JsonReader& r, const std::string& key) {
  const auto v = r.numbers(key, 3);
  return {v[0], v[1], v[2]};
}

nlohmann::json to_json(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

/// A core block given inline, or as {"file": "relative/to/the/scenario.json"}; the result is
/// always the inline object (the effective configuration carries no file references).
nlohmann::json inline_block(JsonReader r, const std::string& scenario_file) {
  if (r.json().is_object() && r.json().size() == 1 && r.json().contains("file")) {
    const std::string rel = r.string("file");
    const fs::path p = fs::path(scenario_file).parent_path() / rel;
    try {
      return config::read_json_file(p.string());
    } catch (const ConfigError& e) {
      r.fail_key("file", e.what());  // names the scenario and the block that points there
    }
  }
  if (!r.json().is_object()) r.fail("expected an object or {\"file\": ...}");
  return r.json();
}

/// Runs a core's loader, turning its error into one that names the scenario file and path.
template <class F>
auto core_section(const std::string& where, F&& load) {
  try {
    return load();
  } catch (const ConfigError&) {
    throw;
  } catch (const std::exception& e) {
    // The core loaders name the section themselves (they are handed `where` as their source).
    const std::string what = e.what();
    throw ConfigError(what.rfind(where, 0) == 0 ? what : where + ": " + what);
  }
}

}  // namespace

void set_path(nlohmann::json& root, const std::string& dotted, const nlohmann::json& value, const std::string& file) {
  nlohmann::json* node = &root;
  std::size_t start = 0;
  for (;;) {
    const std::size_t dot = dotted.find('.', start);
    const std::string part = dotted.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (part.empty()) throw ConfigError("--set " + dotted + ": empty path element");
    const bool last = dot == std::string::npos;
    if (node->is_array()) {
      std::size_t idx = 0;
      try {
        idx = std::stoul(part);
      } catch (...) {
        throw ConfigError("--set " + dotted + ": '" + part + "' is not an index into an array of " + file);
      }
      if (idx >= node->size()) throw ConfigError("--set " + dotted + ": index " + part + " is out of range in " + file);
      node = &(*node)[idx];
    } else if (node->is_object()) {
      if (!node->contains(part)) throw ConfigError("--set " + dotted + ": " + file + " has no key '" + part + "' there");
      node = &(*node)[part];
    } else {
      throw ConfigError("--set " + dotted + ": '" + part + "' goes below a plain value in " + file);
    }
    if (last) {
      *node = value;
      return;
    }
    start = dot + 1;
  }
}


double rho_at(const std::vector<RhoStep>& schedule, double t_s) {
  double rho = schedule.front().rho;
  for (const auto& s : schedule)
    if (t_s >= s.t_s) rho = s.rho;
  return rho;
}

double Scenario::rho_at(double t_s) const { return scenario::rho_at(rho_schedule, t_s); }

std::vector<Eigen::Vector3d> building_wall_points(const Building& b) {
  std::vector<Eigen::Vector3d> pts;
  const Eigen::Vector3d lo = b.min_world_m, hi = b.max_world_m;
  const auto count = [&](double len) { return std::max(1, static_cast<int>(std::ceil(len / b.spacing_m - 1e-9))); };
  const int nz = count(hi.z() - lo.z());
  // Corners in order: (lo.x, lo.y) -> (hi.x, lo.y) -> (hi.x, hi.y) -> (lo.x, hi.y) -> back.
  const Eigen::Vector2d corners[5] = {{lo.x(), lo.y()}, {hi.x(), lo.y()}, {hi.x(), hi.y()}, {lo.x(), hi.y()}, {lo.x(), lo.y()}};
  for (int iz = 0; iz <= nz; ++iz) {
    const double z = lo.z() + (hi.z() - lo.z()) * iz / nz;
    for (int w = 0; w < 4; ++w) {
      const Eigen::Vector2d a = corners[w], c = corners[w + 1];
      const int n = count((c - a).norm());
      for (int i = 0; i < n; ++i) {  // the next wall starts at this wall's end
        const Eigen::Vector2d p = a + (c - a) * (static_cast<double>(i) / n);
        pts.emplace_back(p.x(), p.y(), z);
      }
    }
  }
  return pts;
}

namespace detail {

void read_header(JsonReader& r, Scenario& s, nlohmann::json& eff) {
  s.name = r.string("name");
  eff["name"] = s.name;
  eff["description"] = r.string("description", "");
  s.duration_s = r.number_in("duration_s", 0.001, 86400.0);
  s.steps = static_cast<uint64_t>(std::llround(s.duration_s * 1000.0));
  eff["duration_s"] = s.duration_s;
  s.seed = static_cast<uint64_t>(r.integer_in("seed", 0, INT64_MAX));
  eff["seed"] = s.seed;
}

void read_environment(JsonReader e, Scenario& s, nlohmann::json& eff) {
  s.gravity_m_s2 = e.number_in("gravity_m_s2", 0.0, 100.0);
  s.air_density_kg_m3 = e.number_in("air_density_kg_m3", 0.0, 10.0);
  e.done();
  eff["environment"] = {{"gravity_m_s2", s.gravity_m_s2}, {"air_density_kg_m3", s.air_density_kg_m3}};
}

void read_vehicles(JsonReader vs, Scenario& s, nlohmann::json& eff) {
  if (vs.array_size() != 2) vs.fail("expected exactly 2 vehicles (ids 1 and 2)");
  for (std::size_t i = 0; i < 2; ++i) {
    auto v = vs.element(i);
    VehicleInit vi;
    vi.vehicle_id = static_cast<uint32_t>(v.integer_in("vehicle_id", 1, 2));
    if (vi.vehicle_id != i + 1) v.fail_key("vehicle_id", "vehicles must be listed as 1, then 2");
    vi.p_world_m = vec3(v, "initial_position_m");
    vi.psi_rad = v.number_in("initial_psi_rad", -M_PI, M_PI);
    vi.start = v.one_of("start", {"ground", "hover"}, "ground");
    v.done();
    s.vehicles.push_back(vi);
    eff["vehicles"].push_back({{"vehicle_id", vi.vehicle_id},
                               {"initial_position_m", to_json(vi.p_world_m)},
                               {"initial_psi_rad", vi.psi_rad},
                               {"start", vi.start}});
  }
}

void read_payload(JsonReader p, Scenario& s, nlohmann::json& eff) {
  s.payload_initial_world_m = vec3(p, "initial_position_m");
  s.cable_initial = p.one_of("cable_initial", {"ground", "hanging"}, "ground");
  if (p.has("mass_kg")) s.payload_mass_kg = p.number_in("mass_kg", 0.01, 1000.0);
  p.done();
  eff["payload"] = {{"initial_position_m", to_json(s.payload_initial_world_m)}, {"cable_initial", s.cable_initial}};
}

HelicopterBlock read_helicopter(JsonReader h, const std::string& source, nlohmann::json& eff) {
  const std::string where = source + ": $.helicopter";
  nlohmann::json params = inline_block(h.child("params"), source);
  nlohmann::json gains = inline_block(h.child("adaptation_gains"), source);
  h.done();
  HelicopterBlock b{
      core_section(where + ".params", [&] { return helicopter::params_from_json(params, where + ".params"); }),
      core_section(where + ".adaptation_gains",
                   [&] { return helicopter::adaptation_gains_from_json(gains, where + ".adaptation_gains"); })};
  eff["helicopter"] = {{"params", params}, {"adaptation_gains", gains}};
  return b;
}

cable::CableParams read_cable(JsonReader c, const std::string& source, Scenario& s, nlohmann::json& eff) {
  // Gravity and air density come from $.environment, so the cable and the vehicles can never
  // disagree about them.
  nlohmann::json block = inline_block(c, source);
  const std::pair<const char*, double> env_keys[] = {{"gravity_m_s2", s.gravity_m_s2},
                                                     {"air_density_kg_m3", s.air_density_kg_m3}};
  for (const auto& [k, v] : env_keys) {
    if (block.contains(k) && !(block[k].is_number() && block[k].get<double>() == v))
      c.fail_key(k, "differs from $.environment (" + nlohmann::json(v).dump() + "); set it there only");
    block[k] = v;
  }
  // $.payload.mass_kg replaces the cable block's payload mass: the block is usually a file
  // shared by several scenarios (Table 1), and a campaign varies the mass per run.
  if (s.payload_mass_kg) block["payload_mass_kg"] = *s.payload_mass_kg;
  const auto prm = core_section(source + ": $.cable", [&] { return cable::load_cable_params(block, source + ": $.cable"); });
  s.payload_mass_kg = prm.payload_mass_kg;
  eff["payload"]["mass_kg"] = prm.payload_mass_kg;
  eff["cable"] = cable::to_json(prm);
  eff["cable"].erase("gravity_m_s2");
  eff["cable"].erase("air_density_kg_m3");
  return prm;
}

controller::ControllerParams read_controller(JsonReader c, const std::string& source, nlohmann::json& eff) {
  nlohmann::json block = inline_block(c, source);
  const auto prm = core_section(source + ": $.controller",
                                [&] { return controller::ControllerParams::from_json(block, source + ": $.controller"); });
  eff["controller"] = prm.to_json();
  return prm;
}

void read_reference(JsonReader ref, Scenario& s, nlohmann::json& eff) {
  s.reference.kind = ref.one_of("kind", {"figure_eight", "waypoints"});
  nlohmann::json e = {{"kind", s.reference.kind}};
  if (s.reference.kind == "figure_eight") {
    s.reference.radius_m = ref.number_in("radius_m", 0.0, 1e4);
    s.reference.period_s = ref.number_in("period_s", 1e-3, 1e6);
    s.reference.z0_m = ref.number_in("z0_m", -1e4, 1e4);
    s.reference.climb_m = ref.number_in("climb_m", -1e4, 1e4);
    e.update({{"radius_m", s.reference.radius_m}, {"period_s", s.reference.period_s}, {"z0_m", s.reference.z0_m},
              {"climb_m", s.reference.climb_m}});
  } else {
    auto wps = ref.child("waypoints");
    if (wps.array_size() < 2) wps.fail("expected at least 2 waypoints");
    for (std::size_t i = 0; i < wps.array_size(); ++i) {
      auto w = wps.element(i);
      const double t = w.number_in("t_s", 0.0, 1e6);
      const Eigen::Vector3d p = vec3(w, "p_m");
      w.done();
      if (!s.reference.waypoints.empty() && t <= s.reference.waypoints.back().first)
        w.fail_key("t_s", "waypoint times must increase strictly");
      if (i == 0 && t != 0.0) w.fail_key("t_s", "the first waypoint must be at t = 0");
      s.reference.waypoints.emplace_back(t, p);
      e["waypoints"].push_back({{"t_s", t}, {"p_m", to_json(p)}});
    }
  }
  ref.done();
  eff["reference"] = e;
}

void read_rho_schedule(JsonReader rs, Scenario& s, nlohmann::json& eff) {
  for (std::size_t i = 0; i < rs.array_size(); ++i) {
    auto x = rs.element(i);
    RhoStep st{x.number_in("t_s", 0.0, 1e6), x.number("rho")};
    if (!(st.rho > 0.0 && st.rho < 1.0)) x.fail_key("rho", "must be inside (0, 1)");
    x.done();
    if (i == 0 && st.t_s != 0.0) x.fail_key("t_s", "the first entry must be at t = 0");
    if (i > 0 && st.t_s <= s.rho_schedule.back().t_s) x.fail_key("t_s", "times must increase strictly");
    s.rho_schedule.push_back(st);
    eff["rho_schedule"].push_back({{"t_s", st.t_s}, {"rho", st.rho}});
  }
  if (s.rho_schedule.empty()) rs.fail("expected at least one entry");
}

void read_wind(JsonReader w, Scenario& s, nlohmann::json& eff) {
  eff["wind"] = {{"windows", nlohmann::json::array()}, {"shelters", nlohmann::json::array()}};
  auto wins = w.child("windows");
  for (std::size_t i = 0; i < wins.array_size(); ++i) {
    auto x = wins.element(i);
    const double t0 = x.number_in("t_start_s", 0.0, 1e6), t1 = x.number_in("t_end_s", 0.0, 1e6);
    if (t1 <= t0) x.fail_key("t_end_s", "must be after t_start_s");
    physics::WindWindow win;
    win.t_start_ns = std::llround(t0 * 1e9);
    win.t_end_ns = std::llround(t1 * 1e9);
    win.v_world_m_s = vec3(x, "v_world_m_s");
    x.done();
    s.wind.windows.push_back(win);
    eff["wind"]["windows"].push_back({{"t_start_s", t0}, {"t_end_s", t1}, {"v_world_m_s", to_json(win.v_world_m_s)}});
  }
  // A constant wind blows for the whole run, on top of the windows (the wind-tolerance
  // campaign's runs); written out in the effective configuration, [0, 0, 0] by default.
  Eigen::Vector3d constant = Eigen::Vector3d::Zero();
  if (w.has("constant_v_world_m_s")) constant = vec3(w, "constant_v_world_m_s");
  if (!constant.allFinite() || constant.norm() > 100.0)
    w.fail_key("constant_v_world_m_s", "expected a finite wind of at most 100 m/s");
  s.wind_constant_world_m_s = constant;
  eff["wind"]["constant_v_world_m_s"] = to_json(constant);
  if (constant.norm() > 0.0) {
    physics::WindWindow win;
    win.t_start_ns = 0;
    win.t_end_ns = static_cast<int64_t>(s.steps) * 1'000'000 + 1;  // past the last step
    win.v_world_m_s = constant;
    s.wind.windows.push_back(win);
  }
  auto sh = w.child("shelters");
  for (std::size_t i = 0; i < sh.array_size(); ++i) {
    auto x = sh.element(i);
    physics::ShelterBox b;
    b.min_world_m = vec3(x, "min_world_m");
    b.max_world_m = vec3(x, "max_world_m");
    b.factor = x.number_in("factor", 0.0, 1.0);
    x.done();
    if (!(b.max_world_m.array() > b.min_world_m.array()).all()) x.fail_key("max_world_m", "must exceed min_world_m on every axis");
    s.wind.shelters.push_back(b);
    eff["wind"]["shelters"].push_back(
        {{"min_world_m", to_json(b.min_world_m)}, {"max_world_m", to_json(b.max_world_m)}, {"factor", b.factor}});
  }
  w.done();
}

}  // namespace detail

namespace {

/// One scripted obstacle source ($.obstacles[i]); `e` receives its effective form.
ObstacleSource read_obstacle_source(JsonReader& o, nlohmann::json& e) {
  ObstacleSource src;
  src.source_id = static_cast<uint32_t>(o.integer_in("source_id", 1, 1'000'000));
  src.name = o.string("name");
  if (src.name.size() > 32) o.fail_key("name", "at most 32 characters (IDL string<32>)");
  src.rate_hz = static_cast<uint32_t>(o.integer_in("rate_hz", 1, 1000));
  e = {{"source_id", src.source_id}, {"name", src.name}, {"rate_hz", src.rate_hz},
       {"static_points", nlohmann::json::array()}, {"circles", nlohmann::json::array()},
       {"buildings", nlohmann::json::array()}};
  auto sp = o.child("static_points");
  for (std::size_t k = 0; k < sp.array_size(); ++k) {
    auto x = sp.element(k);
    StaticObstacle so{vec3(x, "p_world_m"), vec3(x, "extent_m"), x.number_in("varsigma", 0.0, 1.0, 0.0)};
    x.done();
    src.static_points.push_back(so);
    e["static_points"].push_back({{"p_world_m", to_json(so.p_world_m)}, {"extent_m", to_json(so.extent_m)}, {"varsigma", so.varsigma}});
  }
  auto cs = o.child("circles");
  for (std::size_t k = 0; k < cs.array_size(); ++k) {
    auto x = cs.element(k);
    CircleObstacle c;
    c.center_world_m = vec3(x, "center_world_m");
    c.radius_m = x.number_in("radius_m", 0.0, 1e4);
    c.period_s = x.number_in("period_s", 1e-3, 1e6);
    c.phase_rad = x.number_in("phase_rad", -M_PI, M_PI, 0.0);
    c.varsigma = x.number_in("varsigma", 0.0, 1.0, 0.0);
    x.done();
    src.circles.push_back(c);
    e["circles"].push_back({{"center_world_m", to_json(c.center_world_m)}, {"radius_m", c.radius_m},
                            {"period_s", c.period_s}, {"phase_rad", c.phase_rad}, {"varsigma", c.varsigma}});
  }
  auto bs = o.child("buildings");
  for (std::size_t k = 0; k < bs.array_size(); ++k) {
    auto x = bs.element(k);
    Building b{vec3(x, "min_world_m"), vec3(x, "max_world_m"), x.number_in("spacing_m", 0.1, 1e3)};
    x.done();
    if (!(b.max_world_m.array() > b.min_world_m.array()).all()) x.fail_key("max_world_m", "must exceed min_world_m on every axis");
    src.buildings.push_back(b);
    e["buildings"].push_back({{"min_world_m", to_json(b.min_world_m)}, {"max_world_m", to_json(b.max_world_m)}, {"spacing_m", b.spacing_m}});
  }
  o.done();
  return src;
}

/// One external source ($.external_sources[i]); `e` receives its effective form.
ExternalSource read_external_source(JsonReader& o, nlohmann::json& e) {
  ExternalSource src;
  src.source_id = static_cast<uint32_t>(o.integer_in("source_id", 1, 1'000'000));
  src.name = o.string("name");
  if (src.name.size() > 32) o.fail_key("name", "at most 32 characters (IDL string<32>)");
  src.rate_hz = o.number_in("rate_hz", 0.01, 1000.0);
  const double max_age_s = o.number_in("max_age_s", 1e-3, 3600.0, 3.0 / src.rate_hz);
  src.max_age_ns = static_cast<int64_t>(std::llround(max_age_s * 1e9));
  e = {{"source_id", src.source_id}, {"name", src.name}, {"rate_hz", src.rate_hz}, {"max_age_s", max_age_s}};
  if (o.has("bounds")) {
    auto b = o.child("bounds");
    const Eigen::Vector3d lo = vec3(b, "min_world_m"), hi = vec3(b, "max_world_m");
    b.done();
    if (!(hi.array() > lo.array()).all()) b.fail_key("max_world_m", "must exceed min_world_m on every axis");
    src.bounds = std::make_pair(lo, hi);
    e["bounds"] = {{"min_world_m", to_json(lo)}, {"max_world_m", to_json(hi)}};
  }
  o.done();
  return src;
}

}  // namespace

namespace detail {

void read_obstacles(JsonReader os, Scenario& s, nlohmann::json& eff) {
  eff["obstacles"] = nlohmann::json::array();
  for (std::size_t i = 0; i < os.array_size(); ++i) {
    auto o = os.element(i);
    nlohmann::json e;
    ObstacleSource src = read_obstacle_source(o, e);
    std::size_t tracks = src.static_points.size() + src.circles.size();
    for (const auto& b : src.buildings) tracks += building_wall_points(b).size();
    if (tracks > 2048) o.fail("has " + std::to_string(tracks) + " tracks; an ObstacleTrackSet holds at most 2048");
    for (const auto& other : s.obstacles)
      if (other.source_id == src.source_id) o.fail_key("source_id", "duplicate source_id " + std::to_string(src.source_id));
    s.obstacles.push_back(std::move(src));
    eff["obstacles"].push_back(e);
  }
}

void read_external_sources(JsonReader xs, Scenario& s, nlohmann::json& eff) {
  eff["external_sources"] = nlohmann::json::array();
  for (std::size_t i = 0; i < xs.array_size(); ++i) {
    auto o = xs.element(i);
    nlohmann::json e;
    ExternalSource src = read_external_source(o, e);
    for (const auto& other : s.obstacles)
      if (other.source_id == src.source_id)
        o.fail_key("source_id", "source_id " + std::to_string(src.source_id) + " is already a scripted obstacle source");
    for (const auto& other : s.external_sources)
      if (other.source_id == src.source_id) o.fail_key("source_id", "duplicate source_id " + std::to_string(src.source_id));
    s.external_sources.push_back(std::move(src));
    eff["external_sources"].push_back(e);
  }
}

void read_lockstep(JsonReader l, Scenario& s, nlohmann::json& eff) {
  s.window_steps = static_cast<uint32_t>(l.integer_in("window_steps", 1, 1000));
  s.progress_every_steps = static_cast<uint32_t>(l.integer_in("progress_every_steps", 1, 64));
  s.command_latency_steps = static_cast<uint32_t>(l.integer_in("command_latency_steps", 0, 1000));
  s.coupling = l.one_of("coupling", {"jacobi", "gauss_seidel"});
  l.done();
  eff["lockstep"] = {{"window_steps", s.window_steps},
                     {"progress_every_steps", s.progress_every_steps},
                     {"command_latency_steps", s.command_latency_steps},
                     {"coupling", s.coupling}};
}

void read_monitor(JsonReader m, Scenario& s, nlohmann::json& eff) {
  s.csv_rate_hz = static_cast<uint32_t>(m.integer_in("csv_rate_hz", 1, 1000));
  m.done();
  eff["monitor"] = {{"csv_rate_hz", s.csv_rate_hz}};
}

}  // namespace detail

Scenario parse_scenario(const nlohmann::json& j, const std::string& source) {
  using namespace detail;
  JsonReader r(j, source);
  Scenario s;
  s.file = source;
  nlohmann::json eff;
  read_header(r, s, eff);
  read_environment(r.child("environment"), s, eff);
  read_vehicles(r.child("vehicles"), s, eff);
  read_payload(r.child("payload"), s, eff);
  read_helicopter(r.child("helicopter"), source, eff);
  read_cable(r.child("cable"), source, s, eff);
  read_controller(r.child("controller"), source, eff);
  read_reference(r.child("reference"), s, eff);
  read_rho_schedule(r.child("rho_schedule"), s, eff);
  read_wind(r.child("wind"), s, eff);
  read_obstacles(r.child("obstacles"), s, eff);
  // Written to the effective configuration only when declared: scenarios without external
  // sources keep their configuration hash.
  if (r.has("external_sources")) read_external_sources(r.child("external_sources"), s, eff);
  read_lockstep(r.child("lockstep"), s, eff);
  read_monitor(r.child("monitor"), s, eff);
  r.done();
  s.effective = eff;
  s.config_hash = common::text_hash64(eff.dump());
  return s;
}

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides,
                       std::optional<double> duration_s) {
  nlohmann::json j = config::read_json_file(path);
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0) throw ConfigError("--set " + o + ": expected path=value");
    const std::string value_text = o.substr(eq + 1);
    nlohmann::json value;
    try {
      value = nlohmann::json::parse(value_text);
    } catch (const nlohmann::json::exception&) {
      value = value_text;  // a bare word (or a number beyond double's range) is a string
    }
    set_path(j, o.substr(0, eq), value, path);
  }
  if (duration_s) {
    if (!j.is_object()) throw ConfigError(path + ": expected an object");
    j["duration_s"] = *duration_s;
  }
  return parse_scenario(j, path);
}

}  // namespace tandem::scenario
