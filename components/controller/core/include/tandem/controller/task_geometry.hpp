// Task variables of Section 3 and their Jacobians, as pure functions of the configuration.
//
// Consumes: q (8), its measured rate q_dot (vehicle velocities in W; heading rates), the
// measured payload position / velocity, obstacle positions / velocities.
// Produces: d, gamma1, gamma2 with J_d, J_gamma1, J_gamma2 (eq. 1-3); the swing angle alpha
// and its rate (controller-notes.md, "Configuration and measured quantities"); the payload
// model xi_l of eq. (4) with J_l and A_l of eq. (5) (erratum 1 applied); the potential field
// V_i of eq. (6) with a_i of eq. (7).
//
// Every quantity stays finite for every finite q. Where the paper's formulas divide by zero
// (vehicles coincident, stacked vertically, d >= 2l) the functions use the limits below and
// report which one was used, so the controller can raise its degeneracy flags.
#pragma once
#include <Eigen/Core>
#include <cmath>

#include "tandem/controller/types.hpp"

namespace tandem::controller {

/// Where the geometry leaves the paper's formulas, and what it does instead.
struct GeometryLimits {
  double cable_length_m = 4.0;     // [m] l of eq. (4)
  double h_min_m = 0.1;            // [m] h is evaluated at d_jac = min(d, 2 sqrt(l^2 - h_min^2))
  double horizontal_min_m = 0.05;  // [m] J_gamma2 gain 1/rho_xy is capped at 1/horizontal_min
  double coincident_m = 1e-9;      // [m] below this d, the 1->2 direction falls back to gamma2
  double swing_min_m = 1e-6;       // [m] below this |r| in the swing plane, alpha_dot := 0
};

/// Formation variables of Section 3.1 and their Jacobians (rows of 8).
struct FormationVariables {
  double d_m = 0.0;             // [m] |xi1 - xi2|
  double d_jac_m = 0.0;         // [m] d used in h and J_l (clamped, see GeometryLimits)
  double h_m = 0.0;             // [m] sqrt(l^2 - d_jac^2 / 4), eq. (4)
  double horizontal_m = 0.0;    // [m] |(x2 - x1, y2 - y1)|
  double gamma1_rad = 0.0;      // asin((z2 - z1)/d), computed as atan2(z2 - z1, rho_xy)
  double gamma2_rad = 0.0;      // atan2(y2 - y1, x2 - x1) (erratum 4), in (-pi, pi]
  Vector3 n_12 = Vector3::UnitX();  // unit vector from vehicle 1 to vehicle 2
  Row8 J_d = Row8::Zero();        // eq. (1)
  Row8 J_gamma1 = Row8::Zero();   // eq. (2)
  Row8 J_gamma2 = Row8::Zero();   // eq. (3)
  bool coincident = false;        // d < coincident_m: n_12 from the gamma angles
  bool vertical_stack = false;    // rho_xy < horizontal_min_m: J_gamma2 gain capped
  bool stretch_limited = false;   // d > 2 sqrt(l^2 - h_min^2): h evaluated at the cap
};

/// Eq. (1)-(3). J_gamma1 is written as (1/d) [-t, 0, t, 0] with t = d n_12 / d gamma1, which is
/// the paper's expression (eq. 2) without its 0/0 at rho_xy = 0; J_gamma2 as
/// (1/rho_xy) [s, -c, 0, 0, -s, c, 0, 0] with (c, s) = (cos, sin) gamma2 (eq. 3, same reason).
FormationVariables formation_variables(const Vector8& q, const GeometryLimits& lim);

/// [I3 0 I3 0]: xi1 + xi2 as a function of q.
Eigen::Matrix<double, 3, 8> vehicle_sum_matrix();

/// Payload model of eq. (4) and its velocity map of eq. (5).
struct PayloadModel {
  Vector3 u = Vector3::Zero();           // [s_a s_g2, -s_a c_g2, -c_a]
  Vector3 xi_l_m = Vector3::Zero();      // [m] eq. (4): (xi1 + xi2)/2 + h u
  Eigen::Matrix<double, 3, 8> J_l = Eigen::Matrix<double, 3, 8>::Zero();  // eq. (5), erratum 1
  Vector3 dxi_dalpha_m = Vector3::Zero();  // [m/rad] h [c_a s_g2, -c_a c_g2, s_a]
  Vector3 A_l_m_s = Vector3::Zero();       // [m/s] eq. (5): dxi_dalpha * alpha_dot
};

/// Eq. (4)-(5) with erratum 1: J_l = 1/2 [I 0 I 0] - d/(4h) u J_d + h s_a [c_g2, s_g2, 0]^T J_gamma2.
PayloadModel payload_model(const Vector8& q, const FormationVariables& fv, double alpha_rad,
                           double alpha_rate_rad_s);

/// Swing angle and its rate from measurements (controller-notes.md):
/// m = (xi1 + xi2)/2, r = xi_l - m, e = [s_g2, -c_g2, 0], alpha = atan2(r.e, -r_z), and
/// alpha_dot from differentiating the same expression with the measured velocities.
struct SwingMeasurement {
  double alpha_rad = 0.0;
  double alpha_rate_rad_s = 0.0;
  bool undefined = false;  // |(r.e, r_z)| < swing_min_m: alpha kept, rate set to 0
};
SwingMeasurement measure_swing(const Vector8& q, const Vector8& q_dot, const Vector3& xi_l_m,
                               const Vector3& v_l_m_s, const FormationVariables& fv, const GeometryLimits& lim);

/// Potential field constants of eq. (6) (Section 6: a = 2, n = 2).
struct PotentialShape {
  double a_x = 2.0, a_y = 2.0, a_z = 2.0;  // [m^n]
  int n = 2;                               // even exponent (erratum 8)
};

/// PotentialShape with the reciprocals of a precomputed (the obstacle loop multiplies).
struct PotentialKernel {
  int n = 2;
  double inv_a_x = 0.5, inv_a_y = 0.5, inv_a_z = 0.5;
};
inline PotentialKernel make_kernel(const PotentialShape& s) { return {s.n, 1.0 / s.a_x, 1.0 / s.a_y, 1.0 / s.a_z}; }

/// One obstacle's potential V_i (eq. 6) at the formation centre xi_c, and the gradient factor
/// a_i of eq. (7) (dV_i/dxi_c = -a_i). `active` is V_i >= varsigma (erratum 7); an inactive
/// obstacle reports V = 0 and a = 0.
struct ObstaclePotential {
  double V = 0.0;
  Vector3 a = Vector3::Zero();
  bool active = false;
};
/// The threshold varsigma with the exponent cut-off that lets far obstacles skip exp():
/// exp(-s) < varsigma whenever s > 1 - ln(varsigma) (a margin of 1 keeps the decision exp()'s own).
struct PotentialThreshold {
  double varsigma = 0.001;
  double s_cutoff = 1.0 - std::log(0.001);
};
inline PotentialThreshold make_threshold(double varsigma) { return {varsigma, 1.0 - std::log(varsigma)}; }

ObstaclePotential obstacle_potential(const Vector3& xi_c_m, const Vector3& xi_o_m, const PotentialKernel& kernel,
                                     const PotentialThreshold& threshold);
inline ObstaclePotential obstacle_potential(const Vector3& xi_c_m, const Vector3& xi_o_m, const PotentialShape& shape,
                                            const PotentialThreshold& threshold) {
  return obstacle_potential(xi_c_m, xi_o_m, make_kernel(shape), threshold);
}

/// The un-thresholded V_i of eq. (6) (for tests and for reporting).
double raw_potential(const Vector3& xi_c_m, const Vector3& xi_o_m, const PotentialShape& shape);

}  // namespace tandem::controller
