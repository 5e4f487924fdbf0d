// Gains and limits of the formation controller (Sections 4 and 6), and their JSON form.
//
// Consumes: a JSON object (or file) with exactly the keys listed in controller_params.cpp's
// table, grouped by task, e.g. {"task2_distance": {"d_min_m": 3, ...}, ...}.
// Produces: ControllerParams. A missing key, an unknown key, a value of the wrong type or out
// of range is a ParamError whose message names the source and the key ("task2_distance.k_d1").
//
// The defaults are the Section 6 constants (controller-notes.md table); the numerical limits
// (tolerances, clamps) are the project's choice and are documented next to each field.
#pragma once
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "tandem/controller/pseudo_inverse.hpp"

namespace tandem::controller {

/// How the task velocities are combined.
enum class Combination {
  kNested,           // eq. (18): v1 + N1 (v2 + N2 (v3 + N3 v4)), the paper's controller (default)
  kStrictAugmented,  // v1 + N1 v2 + N12 v3 + N123 v4, N_1..k the projector of [J1; ..; Jk]
};

const char* combination_name(Combination c);

/// A parameter file or object that cannot be used; the message names source and key.
class ParamError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr int kMaxForceWindowSamples = 1024;

struct ControllerParams {
  // geometry
  double cable_length_m = 4.0;  // [m] l

  // task 1: obstacle avoidance, eq. (6)-(9)
  double potential_a_x = 2.0;  // [m^n]
  double potential_a_y = 2.0;
  double potential_a_z = 2.0;
  int potential_n = 2;          // even (erratum 8)
  double varsigma = 0.001;      // [-] default per-obstacle threshold (erratum 7)
  double k_V = 0.1;             // [1/s]
  int max_obstacles = 2048;     // obstacles per tick (pre-sized buffers; IDL bound is 2048)

  // task 2: distance dead band, eq. (11)
  double d_min_m = 3.0;
  double d_max_m = 5.0;
  double k_d1 = 0.5;   // [m/s]
  double k_d2 = 0.75;  // [1/m]
  // task 2: load share (erratum 5)
  double k_gamma1_1 = 0.01;  // [rad/s]
  double k_gamma1_2 = 0.2;   // [1/N]
  int force_window_samples = 60;
  // task 2: payload altitude
  double k_z1 = 0.75;   // [m/s]
  double k_z2 = 0.475;  // [1/m]

  // task 3: payload x-y
  double k_x1 = 0.75, k_x2 = 0.475;
  double k_y1 = 0.75, k_y2 = 0.475;
  // task 3: swing damping (the project's, not in eq. 16; 0 = the paper's task 3). The payload
  // velocity task 3 commands gets k_swing (r - r_mean), r = the payload's x-y offset from the
  // vehicles' midpoint and r_mean its running mean over about swing_mean_samples samples, so
  // the suspension points follow the pendulum's swing about its (wind-deflected) mean. Why:
  // task 3's position feedback alone takes about k_x1 k_x2 = 0.36 1/s of damping away from the
  // swing (tests/controller/test_closed_loop.cpp, docs/strong-wind.md "Gust recovery").
  double k_swing_1_s = 0.0;      // [1/s]
  int swing_mean_samples = 60;   // [samples] the mean's time constant (1 s at 60 Hz)

  // task 4: formation orientation and headings, eq. (17) with erratum 3
  double k_gamma2_1 = 0.5;  // [rad/s]
  double k_gamma2_2 = 0.75;  // [1/rad]
  double k_psi1_1 = 0.5, k_psi1_2 = 0.75;
  double k_psi2_1 = 0.5, k_psi2_2 = 0.75;
  // task 4 in strong wind (the project's, not in eq. 17; wind_deflection_on_rad = 0 = the
  // paper's task 4). The controller estimates the wind from what it already measures: the
  // hook forces f1, f2 along the cables (payload to vehicle), R = f1 c1 + f2 c2, averaged over
  // wind_mean_samples. R's angle from the vertical, atan2(|R_xy|, R_z), is the cable angle the
  // drag makes against the weight; -R_xy points downwind. Above wind_deflection_on_rad (until
  // it falls below wind_deflection_off_rad) gamma2* is set across the wind, on the side nearest
  // the measured gamma2, and psi1*, psi2* into it. Why: with the formation's axis along the
  // wind the upwind vehicle carries almost all of the drag and eq. (4) has no degree of
  // freedom along the axis; across it the vehicles share the drag and the payload's
  // deflection is eq. (4)'s alpha (docs/strong-wind.md).
  double wind_deflection_on_rad = 0.0;   // [rad] 0 = off
  double wind_deflection_off_rad = 0.0;  // [rad] release threshold, below deflection_on_rad
  // The same latch on the mean's horizontal magnitude |R_xy| (the drag on payload and cables,
  // whatever the payload's weight): engaged above wind_force_on_n, released below
  // wind_force_off_n (0 = this criterion off). What limits the vehicles is the horizontal pull
  // the upwind one must hold along the wind, not the angle: a heavier payload hangs steeper in
  // the same wind (docs/strong-wind.md, the trim table). With both criteria on, either engages
  // and the latch releases when each enabled one is below its off value.
  double wind_force_on_n = 0.0;   // [N] 0 = off
  double wind_force_off_n = 0.0;  // [N] release threshold, below wind_force_on_n
  int wind_mean_samples = 300;           // [samples] the mean's time constant (5 s at 60 Hz)

  // combination
  Combination combination = Combination::kNested;
  // The swing terms A_l of eq. (5) in tasks 1-3 (the paper's controller: on). Off drops the
  // alpha_dot feed-forward; see the report: with a pendulum payload under near-perfect velocity
  // tracking the feed-forward cancels swing velocity by moving the suspension points, which
  // pumps the swing.
  bool swing_feedforward = true;

  // numerics (project choices, not in the paper)
  PinvSettings pinv{};             // SVD tolerance / damping of every pseudo-inverse
  double h_min_m = 0.1;            // [m] h never below this (d near 2l)
  double horizontal_min_m = 0.05;  // [m] vertical-stack limit of the J_gamma2 gain
  double coincident_m = 1e-9;      // [m] vehicles coincide below this distance
  double swing_min_m = 1e-6;       // [m] swing angle rate undefined below this lever arm
  double d_small_m = 0.5;          // [m] raises the "distance small" flag below this d
  double v_ref_min_m_s = 1e-6;     // [m/s] headings are undefined below this x-y speed

  /// The Section 6 constants (same as a default-constructed ControllerParams).
  static ControllerParams section6() { return ControllerParams{}; }

  /// Strict reading: every key present, no unknown key, every value in range.
  static ControllerParams from_json(const nlohmann::json& j, const std::string& source);
  /// Reads a JSON file; `path` is the source named in errors.
  static ControllerParams load_file(const std::string& path);
  /// The same layout from_json reads (round-trips bit for bit).
  nlohmann::json to_json() const;
  /// Range and consistency checks; throws ParamError naming `source` and the key.
  void validate(const std::string& source) const;
};

}  // namespace tandem::controller
