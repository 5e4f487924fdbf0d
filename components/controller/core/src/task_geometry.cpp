// Section 3 task variables and Jacobians; see task_geometry.hpp.
#include "tandem/controller/task_geometry.hpp"

#include <cmath>

namespace tandem::controller {

namespace {

// x^k for a small non-negative integer k, by repeated multiplication (deterministic, exact
// sign for even k, no pow()).
double int_power(double x, int k) {
  double r = 1.0;
  for (int i = 0; i < k; ++i) r *= x;
  return r;
}

}  // namespace

Eigen::Matrix<double, 3, 8> vehicle_sum_matrix() {
  Eigen::Matrix<double, 3, 8> M = Eigen::Matrix<double, 3, 8>::Zero();
  M.block<3, 3>(0, 0).setIdentity();
  M.block<3, 3>(0, 4).setIdentity();
  return M;
}

FormationVariables formation_variables(const Vector8& q, const GeometryLimits& lim) {
  FormationVariables fv;
  const Vector3 delta = vehicle_position(q, 2) - vehicle_position(q, 1);  // xi2 - xi1
  fv.d_m = delta.norm();
  fv.horizontal_m = std::hypot(delta.x(), delta.y());
  fv.gamma2_rad = std::atan2(delta.y(), delta.x());  // erratum 4
  fv.gamma1_rad = std::atan2(delta.z(), fv.horizontal_m);  // = asin((z2 - z1)/d) for d > 0
  const double c2 = std::cos(fv.gamma2_rad), s2 = std::sin(fv.gamma2_rad);
  const double c1 = std::cos(fv.gamma1_rad), s1 = std::sin(fv.gamma1_rad);

  fv.coincident = fv.d_m < lim.coincident_m;
  // Direction 1 -> 2. When the vehicles coincide it is undefined; the angles (atan2 of zeros)
  // still give a unit vector, so J_d stays a unit row.
  fv.n_12 = fv.coincident ? Vector3(c1 * c2, c1 * s2, s1) : Vector3(delta / fv.d_m);

  // eq. (1): J_d = (1/d) [xi1 - xi2, 0, xi2 - xi1, 0] = [-n, 0, n, 0]
  fv.J_d.setZero();
  fv.J_d.segment<3>(0) = -fv.n_12.transpose();
  fv.J_d.segment<3>(4) = fv.n_12.transpose();

  // eq. (2): the paper's 1/sqrt(d^2 - dz^2) [.. -1 .. 1 ..] + (z1 - z2)/(d sqrt(..)) J_d equals
  // (1/d) [-t, 0, t, 0], t = d n_12/d gamma1 = [-s1 c2, -s1 s2, c1], whose norm is bounded.
  const double d_safe = fv.d_m > lim.coincident_m ? fv.d_m : lim.coincident_m;
  const Vector3 t(-s1 * c2, -s1 * s2, c1);
  fv.J_gamma1.setZero();
  fv.J_gamma1.segment<3>(0) = -t.transpose() / d_safe;
  fv.J_gamma1.segment<3>(4) = t.transpose() / d_safe;

  // eq. (3): (1/rho^2)[y2-y1, x1-x2, 0, 0, y1-y2, x2-x1, 0, 0] = (1/rho)[s2, -c2, 0, 0, -s2, c2, 0, 0].
  fv.vertical_stack = fv.horizontal_m < lim.horizontal_min_m;
  const double rho_c = fv.vertical_stack ? lim.horizontal_min_m : fv.horizontal_m;
  fv.J_gamma2.setZero();
  fv.J_gamma2(kX1) = s2 / rho_c;
  fv.J_gamma2(kY1) = -c2 / rho_c;
  fv.J_gamma2(kX2) = -s2 / rho_c;
  fv.J_gamma2(kY2) = c2 / rho_c;

  // h of eq. (4), undefined for d >= 2l: evaluate at the cap so that h >= h_min.
  const double l = lim.cable_length_m;
  const double d_cap = 2.0 * std::sqrt(l * l - lim.h_min_m * lim.h_min_m);
  fv.stretch_limited = fv.d_m > d_cap;
  fv.d_jac_m = fv.stretch_limited ? d_cap : fv.d_m;
  fv.h_m = std::sqrt(l * l - 0.25 * fv.d_jac_m * fv.d_jac_m);
  return fv;
}

PayloadModel payload_model(const Vector8& q, const FormationVariables& fv, double alpha_rad,
                           double alpha_rate_rad_s) {
  PayloadModel pm;
  const double sa = std::sin(alpha_rad), ca = std::cos(alpha_rad);
  const double s2 = std::sin(fv.gamma2_rad), c2 = std::cos(fv.gamma2_rad);
  const double h = fv.h_m;
  pm.u = Vector3(sa * s2, -sa * c2, -ca);
  pm.xi_l_m = 0.5 * (vehicle_position(q, 1) + vehicle_position(q, 2)) + h * pm.u;  // eq. (4)

  // eq. (5), erratum 1: dh/dd = -d/(4h), so the J_d term enters with a minus sign.
  pm.J_l = 0.5 * vehicle_sum_matrix();
  pm.J_l.noalias() -= (fv.d_jac_m / (4.0 * h)) * (pm.u * fv.J_d);
  const Vector3 du_dgamma2(sa * c2, sa * s2, 0.0);
  pm.J_l.noalias() += h * (du_dgamma2 * fv.J_gamma2);

  pm.dxi_dalpha_m = h * Vector3(ca * s2, -ca * c2, sa);
  pm.A_l_m_s = pm.dxi_dalpha_m * alpha_rate_rad_s;
  return pm;
}

SwingMeasurement measure_swing(const Vector8& q, const Vector8& q_dot, const Vector3& xi_l_m,
                               const Vector3& v_l_m_s, const FormationVariables& fv, const GeometryLimits& lim) {
  SwingMeasurement sw;
  const double s2 = std::sin(fv.gamma2_rad), c2 = std::cos(fv.gamma2_rad);
  const Vector3 m = 0.5 * (vehicle_position(q, 1) + vehicle_position(q, 2));
  const Vector3 m_dot = 0.5 * (vehicle_position(q_dot, 1) + vehicle_position(q_dot, 2));
  const Vector3 r = xi_l_m - m;
  const Vector3 r_dot = v_l_m_s - m_dot;
  const Vector3 e(s2, -c2, 0.0);
  const double gamma2_rate = fv.J_gamma2.dot(q_dot.transpose());
  const Vector3 e_dot = Vector3(c2, s2, 0.0) * gamma2_rate;
  const double s = r.dot(e);
  const double c = -r.z();
  sw.alpha_rad = std::atan2(s, c);
  const double den = s * s + c * c;
  if (den < lim.swing_min_m * lim.swing_min_m) {
    sw.undefined = true;
    sw.alpha_rate_rad_s = 0.0;
    return sw;
  }
  const double s_dot = r_dot.dot(e) + r.dot(e_dot);
  const double c_dot = -r_dot.z();
  sw.alpha_rate_rad_s = (c * s_dot - s * c_dot) / den;
  return sw;
}

double raw_potential(const Vector3& xi_c_m, const Vector3& xi_o_m, const PotentialShape& shape) {
  const PotentialKernel k = make_kernel(shape);
  const Vector3 delta = xi_c_m - xi_o_m;
  const double s = int_power(delta.x(), k.n) * k.inv_a_x + int_power(delta.y(), k.n) * k.inv_a_y +
                   int_power(delta.z(), k.n) * k.inv_a_z;
  return std::exp(-s);
}

ObstaclePotential obstacle_potential(const Vector3& xi_c_m, const Vector3& xi_o_m, const PotentialKernel& k,
                                     const PotentialThreshold& threshold) {
  ObstaclePotential op;
  const Vector3 delta = xi_c_m - xi_o_m;
  // (x_c - x_o)^(n-1); the same products as int_power(., n) once multiplied by delta.
  double px, py, pz;
  if (k.n == 2) {  // Section 6
    px = 1.0 * delta.x();
    py = 1.0 * delta.y();
    pz = 1.0 * delta.z();
  } else {
    px = int_power(delta.x(), k.n - 1);
    py = int_power(delta.y(), k.n - 1);
    pz = int_power(delta.z(), k.n - 1);
  }
  const double s = px * delta.x() * k.inv_a_x + py * delta.y() * k.inv_a_y + pz * delta.z() * k.inv_a_z;
  // exp(-s) < varsigma <=> s > -ln(varsigma); the early exit skips exp() for far obstacles
  // (the 500-point walls) with a margin so that the decision is always exp()'s own.
  if (s > threshold.s_cutoff) return op;
  const double V = std::exp(-s);
  if (!(V >= threshold.varsigma)) return op;  // erratum 7: V_i := 0 below the threshold
  op.V = V;
  op.active = true;
  const double nV = static_cast<double>(k.n) * V;
  op.a = Vector3(nV * px * k.inv_a_x, nV * py * k.inv_a_y, nV * pz * k.inv_a_z);
  return op;
}

}  // namespace tandem::controller
