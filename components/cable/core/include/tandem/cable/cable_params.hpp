// Parameters of the cable and payload model (cable-payload-model.md, paper Table 1).
//
// Consumes: a JSON object (a scenario's cable block, or components/cable/core/params/table1.json)
// Produces: CableParams (every number of the model, none hard-coded in the code) and the
//           derived constants (areas, the payload's scaled ground and air-friction constants).
//
// Every key is required; an unknown, missing, mistyped or out-of-range key throws
// std::invalid_argument naming the key and the source.
#pragma once
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <tandem/common/hook_spring.hpp>

namespace tandem::cable {

/// Raw model parameters, as they appear in the scenario (units in the names).
/// The fields have no meaningful defaults on purpose: fill them from a loader.
struct CableParams {
  int masses_per_cable = 0;              // N point masses per cable (39); N + 1 springs per cable
  double link_mass_kg = 0.0;             // mass of one cable point mass (0.0064)
  double cable_diameter_m = 0.0;         // (0.01) link cross-section = diameter x rest length
  double cable_drag_coefficient = 0.0;   // c_d of a link (cylinder seen from the side, 1.0)
  double payload_mass_kg = 0.0;          // (1.5)
  double payload_edge_length_m = 0.0;    // cube edge (0.2); cross-section = edge^2
  double payload_drag_coefficient = 0.0; // c_d of the cube (1.05)
  double spring_rest_length_m = 0.0;     // L of every spring, hook spring included (0.1)
  double spring_rate_n_m = 0.0;          // k (10000)
  double spring_friction_n_s_m = 0.0;    // c on the whole relative velocity (0.2)
  bool spring_tension_only = false;      // true: slack springs push nothing (spec: false)
  double gravity_m_s2 = 0.0;             // g, acting along -z of W (9.7917)
  double air_density_kg_m3 = 0.0;        // rho (1.151)
  double air_friction_n_s_m = 0.0;       // c_air of a link (0.02)
  double ground_height_m = 0.0;          // z of the ground plane in W (0)
  double ground_repulsion_n_m = 0.0;     // k_g of a link (100)
  double ground_friction_n_s_m = 0.0;    // c_gf of a link (0.2), on the horizontal velocity
  double ground_absorption_n_s_m = 0.0;  // c_ga of a link (2), on v_z while moving down
};

/// Constants derived from CableParams (cable-payload-model.md "Forces on a mass" and the
/// paper's footnote 2): never typed in, always computed by derive().
struct DerivedConstants {
  double link_area_m2 = 0.0;          // diameter x rest length
  double payload_area_m2 = 0.0;       // edge^2
  double mass_ratio = 0.0;            // payload mass / link mass
  double area_ratio = 0.0;            // payload area / link area
  double payload_air_friction_n_s_m = 0.0;       // link's x area ratio
  double payload_ground_repulsion_n_m = 0.0;     // link's x mass ratio
  double payload_ground_friction_n_s_m = 0.0;    // link's x mass ratio
  double payload_ground_absorption_n_s_m = 0.0;  // link's x mass ratio
  // Drag factor 1/2 rho c_d A, so that F_drag = -drag_factor |v_rel| v_rel (eq. 21).
  double link_drag_factor_kg_m = 0.0;
  double payload_drag_factor_kg_m = 0.0;
  double cable_length_m = 0.0;        // (N + 1) x rest length, unstretched
  int mass_count = 0;                 // 2 N + 1
};

/// Checks every range (throws std::invalid_argument naming the field and `source`) and
/// computes the derived constants.
DerivedConstants derive(const CableParams& prm, const std::string& source = "CableParams");

/// The spring-damper law shared by the hook spring and every chain spring (all springs are
/// equal, paper Section 5.2). A helicopter shell passes this to its hook-spring evaluation.
tandem::physics::SpringDamperParams spring_params(const CableParams& prm);

/// Reads a cable block. `source` names where it came from (file path, or file:json-pointer)
/// and appears in every error message.
CableParams load_cable_params(const nlohmann::json& j, const std::string& source);

/// Reads a JSON file holding a cable block at its top level, or under `json_pointer`
/// (e.g. "/cable") when given.
CableParams load_cable_params_file(const std::string& path, const std::string& json_pointer = "");

/// The inverse of the loader (every key), e.g. to record the parameters a run used.
nlohmann::json to_json(const CableParams& prm);

}  // namespace tandem::cable
