#include "tandem/view/scene.hpp"

#include <cmath>

namespace tandem::view {

namespace {
using nlohmann::json;

constexpr std::size_t kPathPoints = 4000;  // about 67 s of the 60 Hz reference

json vec(const std::array<double, 3>& p) { return {{"x", p[0]}, {"y", p[1]}, {"z", p[2]}}; }
json quat(const std::array<double, 4>& q) { return {{"x", q[1]}, {"y", q[2]}, {"z", q[3]}, {"w", q[0]}}; }
json pose(const std::array<double, 3>& p, const std::array<double, 4>& q = {1, 0, 0, 0}) {
  return {{"position", vec(p)}, {"orientation", quat(q)}};
}
json color(double r, double g, double b, double a) { return {{"r", r}, {"g", g}, {"b", b}, {"a", a}}; }
json stamp(uint64_t t_ns) { return {{"sec", t_ns / 1'000'000'000u}, {"nsec", t_ns % 1'000'000'000u}}; }

json entity(const std::string& id, uint64_t t_ns) {
  json e{{"timestamp", stamp(t_ns)}, {"frame_id", "world"}, {"id", id},
         {"lifetime", {{"sec", 0}, {"nsec", 0}}}, {"frame_locked", false}, {"metadata", json::array()}};
  for (const char* k : {"arrows", "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models"}) e[k] = json::array();
  return e;
}
json line_strip(const std::vector<std::array<double, 3>>& pts_enu, double thickness, const json& c) {
  json points = json::array();
  for (const auto& p : pts_enu) points.push_back(vec(p));
  return {{"type", 0}, {"pose", pose({0, 0, 0})}, {"thickness", thickness}, {"scale_invariant", false},
          {"points", points}, {"color", c}, {"colors", json::array()}, {"indices", json::array()}};
}
json text(const std::array<double, 3>& p, const std::string& s) {
  return {{"pose", pose(p)}, {"billboard", true}, {"font_size", 14.0}, {"scale_invariant", true},
          {"color", color(1, 1, 1, 1)}, {"text", s}};
}
/// The rotation taking +x to the direction `d` (ENU), [w, x, y, z]; +x itself for a zero `d`.
std::array<double, 4> quat_from_x_to(const std::array<double, 3>& d) {
  const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  if (n <= 0) return {1, 0, 0, 0};
  const double ux = d[0] / n, uy = d[1] / n, uz = d[2] / n;
  // half-way quaternion between (1,0,0) and u: w = 1 + ux, v = (1,0,0) x u = (0, -uz, uy)
  double w = 1 + ux, x = 0, y = -uz, z = uy;
  if (w < 1e-9) return {0, 0, 0, 1};  // opposite: half a turn about z
  const double m = std::sqrt(w * w + x * x + y * y + z * z);
  return {w / m, x / m, y / m, z / m};
}
}  // namespace

std::array<double, 3> enu_from_nwu(const std::array<double, 3>& p) { return {-p[1], p[0], p[2]}; }

std::array<double, 4> enu_quat_from_nwu(const std::array<double, 4>& q) {
  const double c = std::sqrt(0.5);  // q_z(90 deg) = (c, 0, 0, c)
  // Hamilton product (c, 0, 0, c) * (w, x, y, z)
  return {c * (q[0] - q[3]), c * (q[1] - q[2]), c * (q[2] + q[1]), c * (q[3] + q[0])};
}

void SceneBuilder::set_config(const json& cfg) {
  buildings_.clear();
  if (cfg.contains("obstacles") && cfg["obstacles"].is_array())
    for (const auto& src : cfg["obstacles"])
      if (src.contains("buildings") && src["buildings"].is_array())
        for (const auto& b : src["buildings"]) {
          Box box{};
          for (int k = 0; k < 3; ++k) {
            box.min_w_m[k] = b.at("min_world_m").at(k).get<double>();
            box.max_w_m[k] = b.at("max_world_m").at(k).get<double>();
          }
          buildings_.push_back(box);
        }
  const json* t = nullptr;
  if (cfg.contains("controller") && cfg["controller"].contains("task1_obstacles")) t = &cfg["controller"]["task1_obstacles"];
  if (t) {
    a_m_[0] = t->value("a_x", a_m_[0]);
    a_m_[1] = t->value("a_y", a_m_[1]);
    a_m_[2] = t->value("a_z", a_m_[2]);
    n_ = t->value("n", n_);
    varsigma_ = t->value("varsigma", varsigma_);
  }
}

void SceneBuilder::on_reference(const msg::Reference& m) {
  reference_ = m;
  path_w_m_.push_back({m.p_m[0], m.p_m[1], m.p_m[2]});
  if (path_w_m_.size() > kPathPoints) path_w_m_.pop_front();
}

std::array<double, 3> SceneBuilder::activation_semi_axes_m(double varsigma) const {
  const double s = -std::log(varsigma > 0 ? varsigma : varsigma_);
  std::array<double, 3> r{};
  for (int k = 0; k < 3; ++k) r[k] = std::pow(a_m_[k] * s, 1.0 / n_);
  return r;
}

std::string SceneBuilder::update_json(uint64_t t_ns, bool with_static) const {
  json entities = json::array();
  for (const auto& [id, v] : vehicles_) {
    // each moving entity carries the simulated time of its own frame (header.step x 1 ms)
    json e = entity("vehicle_" + std::to_string(id), v.header.step * 1'000'000u);
    const auto p = enu_from_nwu(v.p_world_m);
    const auto q = enu_quat_from_nwu(v.q_world_body);
    // fuselage (X-Cell .60: about 1.4 m long) and the main-rotor disc (1.55 m diameter) above it
    e["cubes"].push_back({{"pose", pose(p, q)}, {"size", vec({1.4, 0.25, 0.4})},
                          {"color", id == 1 ? color(0.9, 0.3, 0.2, 1) : color(0.2, 0.5, 0.9, 1)}});
    e["cylinders"].push_back({{"pose", pose(p, q)}, {"size", vec({1.55, 1.55, 0.03})}, {"bottom_scale", 1.0},
                              {"top_scale", 1.0}, {"color", color(0.8, 0.8, 0.8, 0.35)}});
    e["texts"].push_back(text({p[0], p[1], p[2] + 0.8}, "vehicle " + std::to_string(id)));
    entities.push_back(e);
  }
  if (cable_ && cable_->cable_count > 0 && cable_->nodes_per_cable > 0) {
    json e = entity("cables", cable_->header.step * 1'000'000u);
    const uint32_t per = cable_->nodes_per_cable;
    for (uint32_t c = 0; c < cable_->cable_count; ++c) {
      std::vector<std::array<double, 3>> pts;
      for (uint32_t i = 0; i < per && c * per + i < cable_->p_world_m.size(); ++i) {
        const msg::Vec3& n = cable_->p_world_m[c * per + i];
        const std::array<double, 3> w{n.x, n.y, n.z};
        pts.push_back(enu_from_nwu(w));
      }
      e["lines"].push_back(line_strip(pts, 0.03, color(0.1, 0.1, 0.1, 1)));
    }
    entities.push_back(e);
  }
  if (payload_) {
    json e = entity("payload", payload_->header.step * 1'000'000u);
    e["spheres"].push_back({{"pose", pose(enu_from_nwu(payload_->p_world_m))}, {"size", vec({0.4, 0.4, 0.4})},
                            {"color", payload_->on_ground ? color(0.9, 0.1, 0.1, 1) : color(0.95, 0.75, 0.1, 1)}});
    entities.push_back(e);
  }
  if (reference_) {
    json e = entity("reference", t_ns);
    std::vector<std::array<double, 3>> pts;
    for (const auto& p : path_w_m_) pts.push_back(enu_from_nwu(p));
    e["lines"].push_back(line_strip(pts, 0.05, color(0.2, 0.8, 0.3, 0.8)));
    e["spheres"].push_back({{"pose", pose(enu_from_nwu(reference_->p_m))}, {"size", vec({0.2, 0.2, 0.2})},
                            {"color", color(0.2, 0.8, 0.3, 1)}});
    entities.push_back(e);
  }
  if (wind_) {
    // The uniform wind of the window active at t (shelters are drawn with the buildings' boxes).
    std::array<double, 3> v{0, 0, 0};
    const int64_t t = static_cast<int64_t>(t_ns);
    for (const auto& w : wind_->windows)
      if (t >= w.t_start_ns && t < w.t_end_ns) v = enu_from_nwu(w.v_world_m_s);
    const double speed = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    json e = entity("wind", t_ns);
    std::array<double, 3> at{0, 0, 14};
    if (payload_) {
      const auto p = enu_from_nwu(payload_->p_world_m);
      at = {p[0], p[1], p[2] + 8};
    }
    if (speed > 0) {
      e["arrows"].push_back({{"pose", pose(at, quat_from_x_to(v))}, {"shaft_length", 0.4 * speed}, {"shaft_diameter", 0.1},
                             {"head_length", 0.5}, {"head_diameter", 0.3}, {"color", color(0.3, 0.7, 1.0, 1)}});
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, "wind %.1f m/s", speed);
    e["texts"].push_back(text({at[0], at[1], at[2] + 0.6}, buf));
    entities.push_back(e);
  }
  if (with_static) {
    json obstacles = entity("obstacles", t_ns);
    for (const auto& [src, set] : tracks_)
      for (const auto& tr : set.tracks) {
        const std::array<double, 3> c{tr.p_world_m.x, tr.p_world_m.y, tr.p_world_m.z};
        const auto p = enu_from_nwu(c);
        // half sizes: NWU (ex, ey, ez) -> ENU (ey, ex, ez); a point obstacle is drawn 0.2 m wide
        const std::array<double, 3> size{std::max(0.2, 2 * tr.extent_m.y), std::max(0.2, 2 * tr.extent_m.x),
                                         std::max(0.2, 2 * tr.extent_m.z)};
        obstacles["cubes"].push_back({{"pose", pose(p)}, {"size", vec(size)}, {"color", color(0.6, 0.2, 0.7, 1)}});
        const auto r = activation_semi_axes_m(tr.varsigma);
        obstacles["spheres"].push_back({{"pose", pose(p)}, {"size", vec({2 * r[1], 2 * r[0], 2 * r[2]})},
                                        {"color", color(0.6, 0.2, 0.7, 0.08)}});
      }
    entities.push_back(obstacles);
    json b = entity("buildings", t_ns);
    auto box = [&](const std::array<double, 3>& mn, const std::array<double, 3>& mx, const json& c) {
      const std::array<double, 3> mid = {(mn[0] + mx[0]) / 2, (mn[1] + mx[1]) / 2, (mn[2] + mx[2]) / 2};
      b["cubes"].push_back({{"pose", pose(enu_from_nwu(mid))},
                            {"size", vec({mx[1] - mn[1], mx[0] - mn[0], mx[2] - mn[2]})}, {"color", c}});
    };
    for (const Box& x : buildings_) box(x.min_w_m, x.max_w_m, color(0.55, 0.55, 0.6, 0.6));
    if (wind_)
      for (const auto& s : wind_->shelters) box(s.min_world_m, s.max_world_m, color(0.3, 0.7, 1.0, 0.1));
    entities.push_back(b);
  }
  return json{{"deletions", json::array()}, {"entities", entities}}.dump();
}

const std::string& SceneBuilder::json_schema() {
  static const std::string schema = [] {
    auto obj = [](json props) {
      json req = json::array();
      for (const auto& [k, v] : props.items()) req.push_back(k);
      return json{{"type", "object"}, {"properties", props}, {"required", req}};
    };
    const json num{{"type", "number"}};
    const json v3 = obj({{"x", num}, {"y", num}, {"z", num}});
    const json q = obj({{"x", num}, {"y", num}, {"z", num}, {"w", num}});
    const json col = obj({{"r", num}, {"g", num}, {"b", num}, {"a", num}});
    const json ps = obj({{"position", v3}, {"orientation", q}});
    const json time = obj({{"sec", {{"type", "integer"}, {"minimum", 0}}}, {"nsec", {{"type", "integer"}, {"minimum", 0}}}});
    auto arr = [](const json& item) { return json{{"type", "array"}, {"items", item}}; };
    const json sized = obj({{"pose", ps}, {"size", v3}, {"color", col}});
    const json cyl = obj({{"pose", ps}, {"size", v3}, {"bottom_scale", num}, {"top_scale", num}, {"color", col}});
    const json arrow = obj({{"pose", ps}, {"shaft_length", num}, {"shaft_diameter", num}, {"head_length", num},
                            {"head_diameter", num}, {"color", col}});
    const json line = obj({{"type", {{"type", "integer"}, {"enum", {0, 1, 2}}}}, {"pose", ps}, {"thickness", num},
                           {"scale_invariant", {{"type", "boolean"}}}, {"points", arr(v3)}, {"color", col},
                           {"colors", arr(col)}, {"indices", arr({{"type", "integer"}})}});
    const json txt = obj({{"pose", ps}, {"billboard", {{"type", "boolean"}}}, {"font_size", num},
                          {"scale_invariant", {{"type", "boolean"}}}, {"color", col}, {"text", {{"type", "string"}}}});
    const json kv = obj({{"key", {{"type", "string"}}}, {"value", {{"type", "string"}}}});
    const json ent = obj({{"timestamp", time}, {"frame_id", {{"type", "string"}}}, {"id", {{"type", "string"}}},
                          {"lifetime", time}, {"frame_locked", {{"type", "boolean"}}}, {"metadata", arr(kv)},
                          {"arrows", arr(arrow)}, {"cubes", arr(sized)}, {"spheres", arr(sized)}, {"cylinders", arr(cyl)},
                          {"lines", arr(line)}, {"triangles", arr({{"type", "object"}})}, {"texts", arr(txt)},
                          {"models", arr({{"type", "object"}})}});
    const json del = obj({{"timestamp", time}, {"type", {{"type", "integer"}}}, {"id", {{"type", "string"}}}});
    json s = obj({{"deletions", arr(del)}, {"entities", arr(ent)}});
    s["$schema"] = "https://json-schema.org/draft/2020-12/schema";
    s["title"] = "foxglove.SceneUpdate";
    s["description"] = "An update to the entities of a 3D scene (frame world, ENU)";
    return s.dump();
  }();
  return schema;
}

void LiveStatus::on_run_config(const msg::RunConfig& m) {
  names_.clear();
  for (const auto& e : m.roster) names_[e.component_id] = e.name;
}

std::string LiveStatus::json_text(uint64_t t_ns) const {
  json j{{"t_s", static_cast<double>(t_ns) * 1e-9}, {"rho", rho_}};
  if (telemetry_) {
    const auto& m = *telemetry_;
    j["e_xy_m"] = std::hypot(m.e_xy_m[0], m.e_xy_m[1]);
    j["e_altitude_m"] = m.e_altitude_m;
    j["d_m"] = m.d_m;
    const double f = m.f_filtered_n[0] + m.f_filtered_n[1];
    j["load_share"] = f > 0 ? m.f_filtered_n[0] / f : 0.0;
    j["potential_V"] = m.potential_V;
    j["active_obstacles"] = m.active_obstacles;
    j["inputs_missing"] = (m.flags >> 31) & 1u;
  }
  json members = json::array();
  for (const auto& [id, step] : steps_) {
    const auto n = names_.find(id);
    members.push_back({{"name", n == names_.end() ? "member " + std::to_string(id) : n->second}, {"step", step}});
  }
  j["members"] = members;
  return j.dump();
}

const std::string& LiveStatus::json_schema() {
  static const std::string schema = [] {
    const json num{{"type", "number"}};
    json s{{"$schema", "https://json-schema.org/draft/2020-12/schema"},
           {"title", "tandem.LiveStatus"},
           {"type", "object"},
           {"properties",
            {{"t_s", num}, {"e_xy_m", num}, {"e_altitude_m", num}, {"d_m", num}, {"load_share", num}, {"rho", num},
             {"potential_V", num}, {"active_obstacles", {{"type", "integer"}}}, {"inputs_missing", {{"type", "integer"}}},
             {"members", {{"type", "array"}, {"items", {{"type", "object"}, {"properties", {{"name", {{"type", "string"}}}, {"step", {{"type", "integer"}}}}}}}}}}},
           {"required", {"t_s", "members"}}};
    return s.dump();
  }();
  return schema;
}

}  // namespace tandem::view
