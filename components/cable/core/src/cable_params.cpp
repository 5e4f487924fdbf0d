#include "tandem/cable/cable_params.hpp"

#include <cmath>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <vector>

namespace tandem::cable {
namespace {

enum class Range { positive, non_negative, finite };

struct DoubleKey {
  const char* name;
  double CableParams::*field;
  Range range;
};

// One table drives the loader, the writer and the range checks, so a key cannot be read
// without being checked.
const std::vector<DoubleKey>& double_keys() {
  static const std::vector<DoubleKey> keys = {
      {"link_mass_kg", &CableParams::link_mass_kg, Range::positive},
      {"cable_diameter_m", &CableParams::cable_diameter_m, Range::positive},
      {"cable_drag_coefficient", &CableParams::cable_drag_coefficient, Range::non_negative},
      {"payload_mass_kg", &CableParams::payload_mass_kg, Range::positive},
      {"payload_edge_length_m", &CableParams::payload_edge_length_m, Range::positive},
      {"payload_drag_coefficient", &CableParams::payload_drag_coefficient, Range::non_negative},
      {"spring_rest_length_m", &CableParams::spring_rest_length_m, Range::positive},
      {"spring_rate_n_m", &CableParams::spring_rate_n_m, Range::positive},
      {"spring_friction_n_s_m", &CableParams::spring_friction_n_s_m, Range::non_negative},
      {"gravity_m_s2", &CableParams::gravity_m_s2, Range::non_negative},
      {"air_density_kg_m3", &CableParams::air_density_kg_m3, Range::non_negative},
      {"air_friction_n_s_m", &CableParams::air_friction_n_s_m, Range::non_negative},
      {"ground_height_m", &CableParams::ground_height_m, Range::finite},
      {"ground_repulsion_n_m", &CableParams::ground_repulsion_n_m, Range::non_negative},
      {"ground_friction_n_s_m", &CableParams::ground_friction_n_s_m, Range::non_negative},
      {"ground_absorption_n_s_m", &CableParams::ground_absorption_n_s_m, Range::non_negative},
  };
  return keys;
}

constexpr const char* kMassesKey = "masses_per_cable";
constexpr const char* kTensionOnlyKey = "spring_tension_only";
constexpr int kMaxMassesPerCable = 10000;

[[noreturn]] void fail(const std::string& source, const std::string& key, const std::string& what) {
  throw std::invalid_argument(source + ": cable parameter '" + key + "' " + what);
}

void check_range(const std::string& source, const char* key, double value, Range range) {
  if (!std::isfinite(value)) fail(source, key, "must be finite, got " + std::to_string(value));
  if (range == Range::positive && !(value > 0.0)) fail(source, key, "must be > 0, got " + std::to_string(value));
  if (range == Range::non_negative && !(value >= 0.0))
    fail(source, key, "must be >= 0, got " + std::to_string(value));
}

}  // namespace

DerivedConstants derive(const CableParams& prm, const std::string& source) {
  if (prm.masses_per_cable < 1 || prm.masses_per_cable > kMaxMassesPerCable) {
    fail(source, kMassesKey,
         "must be an integer in [1, " + std::to_string(kMaxMassesPerCable) + "], got " +
             std::to_string(prm.masses_per_cable));
  }
  for (const DoubleKey& k : double_keys()) check_range(source, k.name, prm.*(k.field), k.range);

  DerivedConstants d;
  d.link_area_m2 = prm.cable_diameter_m * prm.spring_rest_length_m;
  d.payload_area_m2 = prm.payload_edge_length_m * prm.payload_edge_length_m;
  d.mass_ratio = prm.payload_mass_kg / prm.link_mass_kg;
  d.area_ratio = d.payload_area_m2 / d.link_area_m2;
  // Footnote 2 of the paper, as cable-payload-model.md reads it: ground constants scale with
  // the mass ratio (so the payload sinks as deep as a link, m g / k_g), air friction with
  // the cross-section ratio.
  d.payload_air_friction_n_s_m = prm.air_friction_n_s_m * d.area_ratio;
  d.payload_ground_repulsion_n_m = prm.ground_repulsion_n_m * d.mass_ratio;
  d.payload_ground_friction_n_s_m = prm.ground_friction_n_s_m * d.mass_ratio;
  d.payload_ground_absorption_n_s_m = prm.ground_absorption_n_s_m * d.mass_ratio;
  d.link_drag_factor_kg_m = 0.5 * prm.air_density_kg_m3 * prm.cable_drag_coefficient * d.link_area_m2;
  d.payload_drag_factor_kg_m = 0.5 * prm.air_density_kg_m3 * prm.payload_drag_coefficient * d.payload_area_m2;
  d.cable_length_m = (prm.masses_per_cable + 1) * prm.spring_rest_length_m;
  d.mass_count = 2 * prm.masses_per_cable + 1;
  return d;
}

tandem::physics::SpringDamperParams spring_params(const CableParams& prm) {
  tandem::physics::SpringDamperParams s;
  s.k_n_m = prm.spring_rate_n_m;
  s.c_n_s_m = prm.spring_friction_n_s_m;
  s.rest_length_m = prm.spring_rest_length_m;
  s.tension_only = prm.spring_tension_only;
  return s;
}

CableParams load_cable_params(const nlohmann::json& j, const std::string& source) {
  if (!j.is_object()) throw std::invalid_argument(source + ": cable parameters must be a JSON object");
  std::set<std::string> known = {kMassesKey, kTensionOnlyKey};
  for (const DoubleKey& k : double_keys()) known.insert(k.name);
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (!known.count(it.key())) fail(source, it.key(), "is unknown");
  }
  for (const std::string& key : known) {
    if (!j.contains(key)) fail(source, key, "is missing");
  }

  CableParams prm;
  const nlohmann::json& n = j.at(kMassesKey);
  if (!n.is_number_integer()) fail(source, kMassesKey, "must be an integer, got " + n.dump());
  const int64_t n64 = n.get<int64_t>();
  if (n64 < 1 || n64 > kMaxMassesPerCable) {
    fail(source, kMassesKey,
         "must be an integer in [1, " + std::to_string(kMaxMassesPerCable) + "], got " + n.dump());
  }
  prm.masses_per_cable = static_cast<int>(n64);

  const nlohmann::json& t = j.at(kTensionOnlyKey);
  if (!t.is_boolean()) fail(source, kTensionOnlyKey, "must be true or false, got " + t.dump());
  prm.spring_tension_only = t.get<bool>();

  for (const DoubleKey& k : double_keys()) {
    const nlohmann::json& v = j.at(k.name);
    if (!v.is_number()) fail(source, k.name, "must be a number, got " + v.dump());
    prm.*(k.field) = v.get<double>();
  }
  derive(prm, source);  // range checks
  return prm;
}

CableParams load_cable_params_file(const std::string& path, const std::string& json_pointer) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot open cable parameter file");
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::invalid_argument(path + ": not valid JSON: " + e.what());
  }
  if (json_pointer.empty()) return load_cable_params(doc, path);
  nlohmann::json::json_pointer ptr;
  try {
    ptr = nlohmann::json::json_pointer(json_pointer);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(path + ": bad JSON pointer '" + json_pointer + "': " + e.what());
  }
  if (!doc.contains(ptr)) throw std::invalid_argument(path + ": no cable block at '" + json_pointer + "'");
  return load_cable_params(doc.at(ptr), path + ":" + json_pointer);
}

nlohmann::json to_json(const CableParams& prm) {
  nlohmann::json j;
  j[kMassesKey] = prm.masses_per_cable;
  j[kTensionOnlyKey] = prm.spring_tension_only;
  for (const DoubleKey& k : double_keys()) j[k.name] = prm.*(k.field);
  return j;
}

}  // namespace tandem::cable
