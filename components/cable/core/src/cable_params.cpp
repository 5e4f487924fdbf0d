#include "tandem/cable/cable_params.hpp"

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "tandem/common/json_reader.hpp"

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

double read_double(tandem::config::JsonReader& r, const DoubleKey& k) {
  switch (k.range) {
    case Range::positive:
      return r.number_above(k.name, 0.0);
    case Range::non_negative:
      return r.number_at_least(k.name, 0.0);
    case Range::finite:
      break;
  }
  return r.number(k.name);
}

CableParams read_cable_params(tandem::config::JsonReader& r) {
  // Unknown keys first: a misspelt key must not be reported as a missing one only.
  std::vector<std::string> known = {kMassesKey, kTensionOnlyKey};
  for (const DoubleKey& k : double_keys()) known.push_back(k.name);
  r.known_keys(known);
  CableParams prm;
  prm.masses_per_cable = static_cast<int>(r.integer_in(kMassesKey, 1, kMaxMassesPerCable));
  prm.spring_tension_only = r.boolean(kTensionOnlyKey);
  for (const DoubleKey& k : double_keys()) prm.*(k.field) = read_double(r, k);
  return prm;
}

}  // namespace

DerivedConstants derive(const CableParams& prm, const std::string& source) {
  load_cable_params(to_json(prm), source);  // the range checks: the loader's, on the same table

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
  return tandem::config::rethrow_as<std::invalid_argument>([&] {
    tandem::config::JsonReader r(j, source);
    return read_cable_params(r);
  });
}

CableParams load_cable_params_file(const std::string& path, const std::string& json_pointer) {
  const nlohmann::json doc =
      tandem::config::rethrow_as<std::invalid_argument>([&] { return tandem::config::read_json_file(path); });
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
