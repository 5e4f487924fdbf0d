// Figure-eight reference and the task-4 orientation references; see reference_trajectory.hpp.
#include "tandem/controller/reference_trajectory.hpp"

#include <cmath>
#include <numbers>

namespace tandem::controller {

ReferenceSample FigureEightReference::sample(double t_s) const {
  const double w = 2.0 * std::numbers::pi / p_.period_s;  // [rad/s]
  const double r = p_.radius_m;
  const double c1 = std::cos(w * t_s), s1 = std::sin(w * t_s);
  const double c2 = std::cos(2.0 * w * t_s), s2 = std::sin(2.0 * w * t_s);
  ReferenceSample ref;
  ref.p_m = Vector3(r * c1, r * s2, p_.z0_m + p_.climb_m * t_s / p_.period_s);
  ref.v_m_s = Vector3(-r * w * s1, 2.0 * r * w * c2, p_.climb_m / p_.period_s);
  ref.a_m_s2 = Vector3(-r * w * w * c1, -4.0 * r * w * w * s2, 0.0);
  ref.j_m_s3 = Vector3(r * w * w * w * s1, -8.0 * r * w * w * w * c2, 0.0);
  ref.rho = rho_.at(t_s);
  return ref;
}

namespace {

double cross2(const Vector2& a, const Vector2& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace

HeadingReference heading_reference(const Vector3& v_m_s, const Vector3& a_m_s2, const Vector3& j_m_s3,
                                   double half_spacing_m, double v_min_m_s) {
  HeadingReference hr;
  const Vector2 w = v_m_s.head<2>(), a = a_m_s2.head<2>(), jk = j_m_s3.head<2>();
  const double s_sq = w.squaredNorm();
  if (!(std::sqrt(s_sq) >= v_min_m_s)) return hr;
  hr.formation_defined = true;
  const double s = std::sqrt(s_sq);
  const Vector2 v_hat = w / s;
  const Vector2 n_perp(-v_hat.y(), v_hat.x());
  // Turn rate of the reference velocity and its derivative:
  //   theta_dot = (w x a)/|w|^2,  theta_ddot = (w x j)/|w|^2 - 2 (w x a)(w . a)/|w|^4.
  const double theta_dot = cross2(w, a) / s_sq;
  const double theta_ddot = cross2(w, jk) / s_sq - 2.0 * cross2(w, a) * w.dot(a) / (s_sq * s_sq);
  // Erratum 4: gamma2 is measured from vehicle 1 to vehicle 2, which points backwards.
  hr.gamma2_rad = wrap_angle(std::atan2(w.y(), w.x()) + std::numbers::pi);
  hr.gamma2_rate_rad_s = theta_dot;
  for (int i = 0; i < 2; ++i) {
    const double sign = i == 0 ? 1.0 : -1.0;  // vehicle 1 ahead, vehicle 2 behind
    // d/dt (x* +- D/2 v_hat) and its derivative; v_hat_dot = theta_dot n, n_dot = -theta_dot v_hat.
    const Vector2 p_dot = w + sign * half_spacing_m * theta_dot * n_perp;
    const Vector2 p_ddot = a + sign * half_spacing_m * (theta_ddot * n_perp - theta_dot * theta_dot * v_hat);
    const double p_sq = p_dot.squaredNorm();
    if (!(std::sqrt(p_sq) >= v_min_m_s)) continue;
    hr.vehicle_defined[i] = true;
    hr.psi_rad[i] = std::atan2(p_dot.y(), p_dot.x());
    hr.psi_rate_rad_s[i] = cross2(p_dot, p_ddot) / p_sq;
  }
  return hr;
}

}  // namespace tandem::controller
