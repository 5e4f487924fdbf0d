// Shared helpers of the controller core tests: random configurations, an independent
// implementation of eq. (4), central finite differences, and input builders.
#pragma once
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "tandem/controller/formation_controller.hpp"
#include "tandem/controller/task_geometry.hpp"

namespace tandem::test {

using namespace tandem::controller;

/// A random non-degenerate configuration: d in [0.8, 7.5] m, |gamma1| <= 0.8 rad.
inline Vector8 random_q(std::mt19937_64& rng, double d_lo = 0.8, double d_hi = 7.5, double g1_max = 0.8) {
  std::uniform_real_distribution<double> box(-10.0, 10.0), dist(d_lo, d_hi), g1(-g1_max, g1_max),
      ang(-std::numbers::pi, std::numbers::pi);
  const Vector3 xi1(box(rng), box(rng), box(rng) + 12.0);
  const double d = dist(rng), a1 = g1(rng), a2 = ang(rng);
  const Vector3 n(std::cos(a1) * std::cos(a2), std::cos(a1) * std::sin(a2), std::sin(a1));
  const Vector3 xi2 = xi1 + d * n;
  Vector8 q;
  q << xi1, ang(rng), xi2, ang(rng);
  return q;
}

inline Vector8 random_rate(std::mt19937_64& rng, double scale = 1.0) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Vector8 v;
  for (int i = 0; i < 8; ++i) v(i) = u(rng);
  return v;
}

/// Eq. (4) written out from the paper, independently of the core:
/// xi_l = (xi1 + xi2)/2 + h [s_a s_g2, -s_a c_g2, -c_a], h = sqrt(l^2 - d^2/4),
/// gamma2 = atan2(y2 - y1, x2 - x1).
inline Vector3 eq4_payload(const Vector8& q, double alpha, double l = 4.0) {
  const Vector3 xi1 = q.segment<3>(0), xi2 = q.segment<3>(4);
  const double d = (xi1 - xi2).norm();
  const double h = std::sqrt(l * l - d * d / 4.0);
  const double g2 = std::atan2(xi2.y() - xi1.y(), xi2.x() - xi1.x());
  return 0.5 * (xi1 + xi2) + h * Vector3(std::sin(alpha) * std::sin(g2), -std::sin(alpha) * std::cos(g2), -std::cos(alpha));
}

/// Central difference of a vector function of q along unit direction k.
template <class F>
auto fd_column(F f, const Vector8& q, int k, double eps = 1e-6) {
  Vector8 qp = q, qm = q;
  qp(k) += eps;
  qm(k) -= eps;
  return ((f(qp) - f(qm)) / (2.0 * eps)).eval();
}

/// Central difference of a scalar function of q: the gradient row.
template <class F>
Row8 fd_gradient(F f, const Vector8& q, double eps = 1e-6) {
  Row8 g;
  for (int k = 0; k < 8; ++k) {
    Vector8 qp = q, qm = q;
    qp(k) += eps;
    qm(k) -= eps;
    g(k) = (f(qp) - f(qm)) / (2.0 * eps);
  }
  return g;
}

/// A controller input with the payload at eq. (4) for swing (alpha, alpha_dot), vehicles moving
/// with q_dot, and a reference at rest near the payload.
inline ControllerInput eq4_input(const Vector8& q, const Vector8& q_dot, double alpha, double alpha_dot) {
  ControllerInput in;
  in.q = q;
  in.q_dot = q_dot;
  in.payload_p_world_m = eq4_payload(q, alpha);
  // Payload velocity: the exact time derivative of eq. (4) along (q_dot, alpha_dot), by a
  // central difference (independent of J_l).
  const double eps = 1e-6;
  in.payload_v_world_m_s = (eq4_payload(q + eps * q_dot, alpha + eps * alpha_dot) -
                            eq4_payload(q - eps * q_dot, alpha - eps * alpha_dot)) /
                           (2.0 * eps);
  in.f1_n = in.f2_n = 10.0;
  in.reference.p_m = in.payload_p_world_m + Vector3(0.3, -0.2, 0.1);
  in.reference.v_m_s = Vector3(0.4, 0.3, 0.05);
  in.reference.rho = 0.5;
  return in;
}

inline bool all_finite(const Vector8& v) { return v.allFinite(); }

inline bool telemetry_finite(const ControllerTelemetry& t) {
  bool ok = std::isfinite(t.potential_V) && std::isfinite(t.potential_max_Vi) && std::isfinite(t.A_V) &&
            std::isfinite(t.distance_band_error_m) && std::isfinite(t.d_tilde_m_s) &&
            std::isfinite(t.gamma1_rate_cmd_rad_s) && std::isfinite(t.altitude_error_m) &&
            std::isfinite(t.gamma2_error_rad) && std::isfinite(t.gamma2_ref_rad) && std::isfinite(t.d_m) &&
            std::isfinite(t.gamma1_rad) && std::isfinite(t.gamma2_rad) && std::isfinite(t.alpha_rad) &&
            std::isfinite(t.alpha_rate_rad_s) && std::isfinite(t.h_m);
  for (int i = 0; i < 2; ++i)
    ok = ok && std::isfinite(t.xy_error_m[i]) && std::isfinite(t.psi_error_rad[i]) &&
         std::isfinite(t.psi_ref_rad[i]) && std::isfinite(t.f_filtered_n[i]);
  for (double c : t.conflict_norm) ok = ok && std::isfinite(c);
  for (const auto& v : t.v_task) ok = ok && v.allFinite();
  return ok;
}

}  // namespace tandem::test
