// Ideal vehicles and payload models; see kinematic_formation.hpp.
#include "tandem/kinematic/kinematic_formation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tandem::kinematic {

namespace {

double wrap_angle(double a) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  double r = std::remainder(a, kTwoPi);
  if (r <= -std::numbers::pi) r += kTwoPi;
  return r;
}

Vector3 pos(const Vector8& q, int i) { return q.segment<3>(i == 1 ? 0 : 4); }

// Tensions T1, T2 >= 0 with T1 c1 + T2 c2 closest to W e_z (exact when the three vectors are
// coplanar, as for the hanging load). c_i: unit vectors from the payload to vehicle i.
void split_weight(const Vector3& c1, const Vector3& c2, double W, double* T1, double* T2) {
  const double c12 = c1.dot(c2);
  const double det = 1.0 - c12 * c12;
  if (det < 1e-12) {  // parallel cables: the split is indeterminate; share evenly
    *T1 = *T2 = 0.5 * W / std::max(1e-12, std::abs(c1.z()));
    return;
  }
  // Normal equations of the 3 x 2 least-squares problem [c1 c2] T = W e_z.
  const double b1 = W * c1.z(), b2 = W * c2.z();
  *T1 = std::max(0.0, (b1 - c12 * b2) / det);
  *T2 = std::max(0.0, (b2 - c12 * b1) / det);
}

void apply_forces(PayloadState& s, const Vector3& xi1, const Vector3& xi2, double T1, double T2) {
  const Vector3 r1 = s.p_world_m - xi1, r2 = s.p_world_m - xi2;  // vehicle -> payload
  const double n1 = r1.norm(), n2 = r2.norm();
  s.f1_world_n = n1 > 0.0 ? Vector3(T1 * r1 / n1) : Vector3(0.0, 0.0, -T1);
  s.f2_world_n = n2 > 0.0 ? Vector3(T2 * r2 / n2) : Vector3(0.0, 0.0, -T2);
  s.f1_n = s.f1_world_n.norm();
  s.f2_n = s.f2_world_n.norm();
}

// Ground contact: the payload rests on the ground, both cables slack, no load on the vehicles.
bool apply_ground(PayloadState& s, const KinematicParams& p) {
  if (!p.ground_contact || !(s.p_world_m.z() < p.ground_z_m)) return false;
  s.p_world_m.z() = p.ground_z_m;
  s.v_world_m_s.z() = 0.0;
  s.on_ground = true;
  s.cable1_taut = s.cable2_taut = false;
  s.f1_world_n.setZero();
  s.f2_world_n.setZero();
  s.f1_n = s.f2_n = 0.0;
  return true;
}

}  // namespace

PayloadState hanging_payload(const Vector8& q, const Vector8& q_dot, const KinematicParams& p) {
  PayloadState s;
  const double l = p.cable_length_m, W = p.weight_n();
  const Vector3 xi1 = pos(q, 1), xi2 = pos(q, 2);
  const Vector3 xi1_dot = pos(q_dot, 1), xi2_dot = pos(q_dot, 2);
  const Vector3 ez = Vector3::UnitZ();
  const Vector3 delta = xi2 - xi1;
  const double d = delta.norm();

  const Vector3 below1 = xi1 - l * ez, below2 = xi2 - l * ez;
  const bool single1 = (below1 - xi2).norm() <= l;  // vehicle 1 alone holds it lowest
  const bool single2 = (below2 - xi1).norm() <= l;

  if (d < 1e-9) {  // coincident vehicles: both cables vertical, load shared evenly
    s.p_world_m = below1;
    s.v_world_m_s = 0.5 * (xi1_dot + xi2_dot);
    s.cable1_taut = s.cable2_taut = true;
    apply_forces(s, xi1, xi2, 0.5 * W, 0.5 * W);
  } else if (single1 && (!single2 || below1.z() <= below2.z())) {
    s.p_world_m = below1;
    s.v_world_m_s = xi1_dot;
    s.cable1_taut = true;
    apply_forces(s, xi1, xi2, W, 0.0);
  } else if (single2) {
    s.p_world_m = below2;
    s.v_world_m_s = xi2_dot;
    s.cable2_taut = true;
    apply_forces(s, xi1, xi2, 0.0, W);
  } else if (d <= 2.0 * l) {
    // Both taut: lowest point of the circle of radius h about the midpoint, in the plane
    // normal to n. w = unit projection of -e_z onto that plane (non-zero here: the vertical
    // cases are single-cable ones).
    const Vector3 n = delta / d;
    const Vector3 delta_dot = xi2_dot - xi1_dot;
    const Vector3 nd = (delta_dot - n * n.dot(delta_dot)) / d;  // d n / dt
    const double d_dot = n.dot(delta_dot);
    const double h = std::sqrt(std::max(0.0, l * l - 0.25 * d * d));
    const double h_dot = h > 0.0 ? -(d / (4.0 * h)) * d_dot : 0.0;
    const Vector3 g = -ez + n.z() * n;
    const double g_norm = g.norm();
    const Vector3 w = g / g_norm;
    const Vector3 g_dot = nd.z() * n + n.z() * nd;
    const Vector3 w_dot = (g_dot - w * w.dot(g_dot)) / g_norm;
    const Vector3 m = 0.5 * (xi1 + xi2), m_dot = 0.5 * (xi1_dot + xi2_dot);
    s.p_world_m = m + h * w;
    s.v_world_m_s = m_dot + h_dot * w + h * w_dot;
    s.cable1_taut = s.cable2_taut = true;
    double T1 = 0.0, T2 = 0.0;
    split_weight((xi1 - s.p_world_m) / l, (xi2 - s.p_world_m) / l, W, &T1, &T2);
    apply_forces(s, xi1, xi2, T1, T2);
  } else {
    // d > 2l: no position satisfies both cables. Report the midpoint and the even split.
    s.overstretched = true;
    s.p_world_m = 0.5 * (xi1 + xi2);
    s.v_world_m_s = 0.5 * (xi1_dot + xi2_dot);
    s.cable1_taut = s.cable2_taut = true;
    apply_forces(s, xi1, xi2, 0.5 * W, 0.5 * W);
  }
  apply_ground(s, p);
  return s;
}

PayloadState swing_payload(const Vector8& q, const Vector8& q_dot, const SwingState& swing,
                           const KinematicParams& p) {
  PayloadState s;
  const double l = p.cable_length_m;
  const Vector3 xi1 = pos(q, 1), xi2 = pos(q, 2);
  const Vector3 xi1_dot = pos(q_dot, 1), xi2_dot = pos(q_dot, 2);
  const Vector3 delta = xi2 - xi1, delta_dot = xi2_dot - xi1_dot;
  const double d = delta.norm();
  const double rho_sq = delta.x() * delta.x() + delta.y() * delta.y();
  const double g2 = std::atan2(delta.y(), delta.x());
  const double g2_dot = rho_sq > 1e-18 ? (delta.x() * delta_dot.y() - delta.y() * delta_dot.x()) / rho_sq : 0.0;
  const double d_dot = d > 0.0 ? delta.dot(delta_dot) / d : 0.0;
  s.overstretched = d > 2.0 * l;
  const double h = s.overstretched ? 0.0 : std::sqrt(l * l - 0.25 * d * d);
  const double h_dot = h > 0.0 ? -(d / (4.0 * h)) * d_dot : 0.0;  // dh/dd = -d/(4h) (erratum 1)
  const double sa = std::sin(swing.alpha_rad), ca = std::cos(swing.alpha_rad);
  const double s2 = std::sin(g2), c2 = std::cos(g2);
  const Vector3 u(sa * s2, -sa * c2, -ca);
  const Vector3 du_dalpha(ca * s2, -ca * c2, sa);
  const Vector3 du_dgamma2(sa * c2, sa * s2, 0.0);
  s.p_world_m = 0.5 * (xi1 + xi2) + h * u;  // eq. (4)
  s.v_world_m_s = 0.5 * (xi1_dot + xi2_dot) + h_dot * u + h * (du_dalpha * swing.alpha_rate_rad_s + du_dgamma2 * g2_dot);
  s.cable1_taut = s.cable2_taut = true;
  const Vector3 r1 = xi1 - s.p_world_m, r2 = xi2 - s.p_world_m;
  double T1 = 0.5 * p.weight_n(), T2 = T1;
  if (r1.norm() > 0.0 && r2.norm() > 0.0) split_weight(r1.normalized(), r2.normalized(), p.weight_n(), &T1, &T2);
  apply_forces(s, xi1, xi2, T1, T2);
  apply_ground(s, p);
  return s;
}

KinematicFormation::KinematicFormation(const KinematicParams& params, const Vector8& q0, PayloadModelKind model)
    : params_(params), model_(model), q_(q0) {
  q_(3) = wrap_angle(q_(3));
  q_(7) = wrap_angle(q_(7));
}

void KinematicFormation::step(const Vector8& v_c, double dt_s) {
  if (model_ == PayloadModelKind::kPendulum) {
    const Vector3 delta = pos(q_, 2) - pos(q_, 1);
    const double d = delta.norm(), l = params_.cable_length_m;
    const double h = d < 2.0 * l ? std::sqrt(l * l - 0.25 * d * d) : 0.0;
    if (h > 1e-6) {
      // A jump of the midpoint velocity leaves the payload's inertial velocity unchanged, so
      // its velocity relative to the midpoint changes by -dv; its part along the swing tangent
      // du/dalpha changes alpha_dot.
      const double g2 = std::atan2(delta.y(), delta.x());
      const double sa = std::sin(swing_.alpha_rad), ca = std::cos(swing_.alpha_rad);
      const Vector3 tangent(ca * std::sin(g2), -ca * std::cos(g2), sa);
      const Vector3 dv_mid = 0.5 * (pos(v_c, 1) + pos(v_c, 2)) - 0.5 * (pos(q_dot_, 1) + pos(q_dot_, 2));
      swing_.alpha_rate_rad_s -= dv_mid.dot(tangent) / h;
      // alpha_ddot = -(g/h) sin(alpha) - c alpha_dot, RK4 in sub-steps of at most 1 ms.
      const int n_sub = std::max(1, static_cast<int>(std::ceil(dt_s / 1e-3)));
      const double hs = dt_s / n_sub, k = params_.gravity_m_s2 / h, c = params_.pendulum_damping_1_s;
      auto f = [&](double a, double ad) { return -k * std::sin(a) - c * ad; };
      double a = swing_.alpha_rad, ad = swing_.alpha_rate_rad_s;
      for (int i = 0; i < n_sub; ++i) {
        const double k1a = ad, k1v = f(a, ad);
        const double k2a = ad + 0.5 * hs * k1v, k2v = f(a + 0.5 * hs * k1a, ad + 0.5 * hs * k1v);
        const double k3a = ad + 0.5 * hs * k2v, k3v = f(a + 0.5 * hs * k2a, ad + 0.5 * hs * k2v);
        const double k4a = ad + hs * k3v, k4v = f(a + hs * k3a, ad + hs * k3v);
        a += hs / 6.0 * (k1a + 2.0 * k2a + 2.0 * k3a + k4a);
        ad += hs / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
      }
      swing_.alpha_rad = a;
      swing_.alpha_rate_rad_s = ad;
    }
  }
  q_ += v_c * dt_s;
  q_(3) = wrap_angle(q_(3));
  q_(7) = wrap_angle(q_(7));
  q_dot_ = v_c;
}

PayloadState KinematicFormation::payload() const {
  if (model_ == PayloadModelKind::kHanging) return hanging_payload(q_, q_dot_, params_);
  return swing_payload(q_, q_dot_, swing_, params_);
}

}  // namespace tandem::kinematic
