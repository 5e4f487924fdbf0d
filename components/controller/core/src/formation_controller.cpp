// The NSB formation controller; see formation_controller.hpp.
#include "tandem/controller/formation_controller.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "tandem/controller/pseudo_inverse.hpp"

namespace tandem::controller {

namespace {

constexpr const char* kFlagNames[kControllerFlagCount] = {
    "vehicles_coincident", "distance_small",      "stretch_limit",         "vertical_stack",
    "reference_heading_held", "vehicle_heading_held", "swing_undefined", "obstacle_gradient_zero",
    "task2_rank_deficient", "task3_rank_deficient", "task4_rank_deficient", "force_window_filling",
    "obstacle_active",     "wind_across",
};

void require_finite(double v, const char* field) {
  if (!std::isfinite(v)) throw std::invalid_argument(std::string("ControllerInput.") + field + " is not finite");
}

template <class V>
void require_finite_vec(const V& v, const char* field) {
  for (int i = 0; i < v.size(); ++i)
    if (!std::isfinite(v(i)))
      throw std::invalid_argument(std::string("ControllerInput.") + field + "[" + std::to_string(i) +
                                  "] is not finite");
}

}  // namespace

const char* controller_flag_name(uint32_t bit) {
  for (int i = 0; i < kControllerFlagCount; ++i)
    if (bit == (1u << i)) return kFlagNames[i];
  return "";
}

std::string describe_flags(uint32_t flags) {
  std::string s;
  for (int i = 0; i < kControllerFlagCount; ++i) {
    if (flags & (1u << i)) {
      if (!s.empty()) s += "|";
      s += kFlagNames[i];
    }
  }
  return s;
}

FormationController::FormationController(const ControllerParams& params) : params_(params) {
  params_.validate("FormationController");
  limits_.cable_length_m = params_.cable_length_m;
  limits_.h_min_m = params_.h_min_m;
  limits_.horizontal_min_m = params_.horizontal_min_m;
  limits_.coincident_m = params_.coincident_m;
  limits_.swing_min_m = params_.swing_min_m;
  kernel_ = make_kernel(PotentialShape{params_.potential_a_x, params_.potential_a_y, params_.potential_a_z,
                                        params_.potential_n});
  default_threshold_ = make_threshold(params_.varsigma);
  window_ = params_.force_window_samples;
  active_flags_.assign(static_cast<std::size_t>(params_.max_obstacles), 0);
  reset();
}

void FormationController::reset() {
  sample_ = 0;
  window_count_ = 0;
  window_head_ = 0;
  f1_window_.fill(0.0);
  f2_window_.fill(0.0);
  gamma2_ref_valid_ = false;
  gamma2_ref_held_ = 0.0;
  psi_ref_valid_ = {false, false};
  psi_ref_held_ = {0.0, 0.0};
  swing_mean_valid_ = false;
  swing_mean_m_.setZero();
  wind_mean_valid_ = false;
  wind_mean_n_.setZero();
  wind_side_ = 0.0;
  std::fill(active_flags_.begin(), active_flags_.end(), 0);
  last_obstacle_count_ = 0;
}

double FormationController::window_mean(const std::array<double, kMaxForceWindowSamples>& w) const {
  if (window_count_ == 0) return 0.0;
  // Oldest to newest, every tick from scratch: a fixed summation order and no running-sum drift.
  int idx = (window_head_ - window_count_ + window_) % window_;
  double sum = 0.0;
  for (int k = 0; k < window_count_; ++k) {
    sum += w[static_cast<std::size_t>(idx)];
    idx = idx + 1 == window_ ? 0 : idx + 1;
  }
  return sum / static_cast<double>(window_count_);
}

void FormationController::validate_input(const ControllerInput& in) const {
  require_finite_vec(in.q, "q");
  require_finite_vec(in.q_dot, "q_dot");
  require_finite_vec(in.payload_p_world_m, "payload_p_world_m");
  require_finite_vec(in.payload_v_world_m_s, "payload_v_world_m_s");
  require_finite(in.f1_n, "f1_n");
  require_finite(in.f2_n, "f2_n");
  if (in.f1_n < 0.0) throw std::invalid_argument("ControllerInput.f1_n is negative (a force norm)");
  if (in.f2_n < 0.0) throw std::invalid_argument("ControllerInput.f2_n is negative (a force norm)");
  require_finite_vec(in.reference.p_m, "reference.p_m");
  require_finite_vec(in.reference.v_m_s, "reference.v_m_s");
  require_finite_vec(in.reference.a_m_s2, "reference.a_m_s2");
  require_finite_vec(in.reference.j_m_s3, "reference.j_m_s3");
  if (!(in.reference.rho > 0.0 && in.reference.rho < 1.0))
    throw std::invalid_argument("ControllerInput.reference.rho = " + std::to_string(in.reference.rho) +
                                " is outside (0, 1)");
  if (in.obstacles.size() > active_flags_.size())
    throw std::invalid_argument("ControllerInput.obstacles has " + std::to_string(in.obstacles.size()) +
                                " entries, more than params.max_obstacles = " + std::to_string(active_flags_.size()));
  for (std::size_t i = 0; i < in.obstacles.size(); ++i) {
    const auto& o = in.obstacles[i];
    // Names are built only on the error path: tick() allocates nothing on good input.
    if (!o.p_world_m.allFinite() || !o.v_world_m_s.allFinite())
      throw std::invalid_argument("ControllerInput.obstacles[" + std::to_string(i) +
                                  "] position or velocity is not finite");
    if (!(o.varsigma >= 0.0 && o.varsigma <= 1.0))
      throw std::invalid_argument("ControllerInput.obstacles[" + std::to_string(i) +
                                  "].varsigma is outside [0, 1] (0 = default)");
  }
}

ControllerOutput FormationController::tick(const ControllerInput& in) { return tick(in, nullptr); }

std::array<double, 2> FormationController::filter_forces(const ControllerInput& in, uint32_t& flags) {
  // Sliding-window means of the load-force norms (Section 4.1, 60 samples).
  f1_window_[static_cast<std::size_t>(window_head_)] = in.f1_n;
  f2_window_[static_cast<std::size_t>(window_head_)] = in.f2_n;
  window_head_ = window_head_ + 1 == window_ ? 0 : window_head_ + 1;
  if (window_count_ < window_) ++window_count_;
  const double f1c = window_mean(f1_window_);
  const double f2c = window_mean(f2_window_);
  if (window_count_ < window_) flags |= kFlagForceWindowFilling;
  return {f1c, f2c};
}

void FormationController::obstacle_task(const ControllerInput& in, const PayloadModel& pm, const Vector3& A_l,
                                        TaskSet& ts, ControllerTelemetry& tm) {
  // Task 1: obstacle avoidance (Section 3.3, eq. 6-9).
  const Vector8& q = in.q;
  const Vector3& xi_l = in.payload_p_world_m;
  const Vector3 xi_c = (vehicle_position(q, 1) + vehicle_position(q, 2) + xi_l) / 3.0;
  double V = 0.0, V_max = 0.0, a_dot_vo = 0.0;
  Vector3 a_sum = Vector3::Zero();
  uint32_t n_active = 0;
  PotentialThreshold custom = default_threshold_;
  for (std::size_t i = 0; i < in.obstacles.size(); ++i) {
    const ObstacleInput& o = in.obstacles[i];
    const PotentialThreshold* thr = &default_threshold_;
    if (o.varsigma > 0.0) {
      if (o.varsigma != custom.varsigma) custom = make_threshold(o.varsigma);
      thr = &custom;
    }
    const ObstaclePotential op = obstacle_potential(xi_c, o.p_world_m, kernel_, *thr);
    active_flags_[i] = op.active ? 1 : 0;
    if (!op.active) continue;
    V += op.V;
    a_sum += op.a;
    a_dot_vo += op.a.dot(o.v_world_m_s);
    if (op.V > V_max) V_max = op.V;
    ++n_active;
  }
  last_obstacle_count_ = in.obstacles.size();
  // eq. (7)-(8): J_V = -(1/3) a^T (J_l + [I 0 I 0]), A_V = a^T (xi_o_dot - A_l / 3), summed.
  const Eigen::Matrix<double, 3, 8> J_c = (pm.J_l + vehicle_sum_matrix()) / 3.0;
  ts.J1 = -(a_sum.transpose() * J_c);
  const double A_V = a_dot_vo - a_sum.dot(A_l) / 3.0;
  ts.u1 = -params_.k_V * V - A_V;  // eq. (9)
  tm.potential_V = V;
  tm.potential_max_Vi = V_max;
  tm.active_obstacles = n_active;
  tm.A_V = A_V;
}

namespace {

/// Task 2: [d; gamma1; z_l] (eq. 11-13), from the filtered force norms f1c, f2c.
void distance_task(const ControllerParams& P, const ControllerInput& in, const FormationVariables& fv,
                   const PayloadModel& pm, const Vector3& A_l, double f1c, double f2c, TaskSet& ts,
                   ControllerTelemetry& tm) {
  const ReferenceSample& ref = in.reference;
  double d_tilde = 0.0;  // eq. (11)
  if (fv.d_m < P.d_min_m)
    d_tilde = -P.k_d1 * std::tanh(P.k_d2 * (fv.d_m - P.d_min_m));
  else if (fv.d_m > P.d_max_m)
    d_tilde = -P.k_d1 * std::tanh(P.k_d2 * (fv.d_m - P.d_max_m));
  // Erratum 5: the row commands the gamma1 rate itself.
  const double rho = ref.rho;
  const double gamma1_rate = P.k_gamma1_1 * std::tanh(P.k_gamma1_2 * (f1c / rho - f2c / (1.0 - rho)));
  const double e_z = in.payload_p_world_m.z() - ref.p_m.z();
  ts.J2.row(0) = fv.J_d;
  ts.J2.row(1) = fv.J_gamma1;
  ts.J2.row(2) = pm.J_l.row(2);
  ts.u2 = Vector3(d_tilde, gamma1_rate, ref.v_m_s.z() - P.k_z1 * std::tanh(P.k_z2 * e_z) - A_l.z());
  tm.distance_band_error_m = fv.d_m - std::clamp(fv.d_m, P.d_min_m, P.d_max_m);
  tm.d_tilde_m_s = d_tilde;
  tm.gamma1_rate_cmd_rad_s = gamma1_rate;
  tm.altitude_error_m = e_z;
}

/// Task 3: payload x-y (eq. 15-16), plus the swing damping (zero with k_swing = 0).
void xy_task(const ControllerParams& P, const ControllerInput& in, const PayloadModel& pm, const Vector3& A_l,
             const Vector2& swing_damping, TaskSet& ts, ControllerTelemetry& tm) {
  const Vector3& xi_l = in.payload_p_world_m;
  const ReferenceSample& ref = in.reference;
  const double e_x = xi_l.x() - ref.p_m.x(), e_y = xi_l.y() - ref.p_m.y();
  ts.J3 = pm.J_l.topRows<2>();
  ts.u3 = Vector2(ref.v_m_s.x() - P.k_x1 * std::tanh(P.k_x2 * e_x) - A_l.x(),
                  ref.v_m_s.y() - P.k_y1 * std::tanh(P.k_y2 * e_y) - A_l.y()) +
          swing_damping;
  tm.xy_error_m = {e_x, e_y};
}

}  // namespace

Vector2 FormationController::swing_damping(const ControllerInput& in) {
  // The payload hangs as a pendulum below the vehicles' midpoint m; its x-y offset r = xi_l - m
  // swings about a mean set by the wind and the formation's accelerations. Task 3 feeds back
  // the payload's position only: through the suspension points that adds about -k_x1 k_x2 of
  // damping to the swing, which then decays at a few percent per period. Moving the
  // suspension points with the swing's deviation from its mean, v += k_swing (r - r_mean),
  // is the classic crane anti-sway law: with r - r_mean = y, the pendulum y'' + w^2 y = -a_m
  // gets a_m = k_swing y' (plus the filter's lag), a damping term. The mean (a first-order
  // filter of swing_mean_samples samples, about the swing's period / 4 at 60 Hz) keeps the
  // steady deflection out of it, so a constant wind leaves no tracking bias.
  const Vector3 m = 0.5 * (vehicle_position(in.q, 1) + vehicle_position(in.q, 2));
  const Vector2 r = (in.payload_p_world_m - m).head<2>();
  if (!swing_mean_valid_) {
    swing_mean_m_ = r;
    swing_mean_valid_ = true;
  } else {
    swing_mean_m_ += (r - swing_mean_m_) / static_cast<double>(params_.swing_mean_samples);
  }
  return params_.k_swing_1_s * (r - swing_mean_m_);
}

bool FormationController::wind_across(const ControllerInput& in, const FormationVariables& fv,
                                      ControllerTelemetry& tm) {
  // The vehicles hold the cables and the payload against their weight and the wind's drag. The
  // measured hook forces along the cables, R = f1 c1 + f2 c2 (c_i the unit vector from the
  // payload to vehicle i, the cable taken as straight), are that load's reaction: its
  // horizontal part is the drag (the weight has none), pointing upwind, and its angle from the
  // vertical, atan2(|R_xy|, R_z), is the cable angle drag / weight sets, whatever the
  // formation's orientation (both cables loaded or the downwind one slack). The running mean
  // over wind_mean_samples (5 s) averages the swing and the force noise out. The latch engages
  // above wind_force_on_n (the mean's |R_xy|) or deflection_on_rad (each criterion that is on)
  // while the payload hangs (more than l/4 below the vehicles' midpoint: not resting on the
  // ground) and releases when each is below its off value; at engagement
  // it picks the across direction nearest the measured gamma2 and keeps that side, so the
  // formation turns by at most 90 deg and never flips while the latch holds.
  const Vector3& xi_l = in.payload_p_world_m;
  Vector3 R = Vector3::Zero();
  for (int i = 1; i <= 2; ++i) {
    const Vector3 c = vehicle_position(in.q, i) - xi_l;
    const double n = c.norm();
    if (n > params_.coincident_m) R += (i == 1 ? in.f1_n : in.f2_n) * (c / n);
  }
  if (!wind_mean_valid_) {
    wind_mean_n_ = R;
    wind_mean_valid_ = true;
  } else {
    wind_mean_n_ += (R - wind_mean_n_) / static_cast<double>(params_.wind_mean_samples);
  }
  const double deflection = std::atan2(wind_mean_n_.head<2>().norm(), wind_mean_n_.z());
  const double direction = std::atan2(-wind_mean_n_.y(), -wind_mean_n_.x());  // downwind
  tm.wind_deflection_rad = deflection;
  tm.wind_direction_rad = direction;
  // The horizontal magnitude is the drag itself (payload and cables), which is what the upwind
  // vehicle must hold along the wind, whatever the payload's weight; the angle alone engages a
  // heavier payload later in the same wind.
  const double force_h = wind_mean_n_.head<2>().norm();
  const bool by_angle = params_.wind_deflection_on_rad > 0.0;
  const bool by_force = params_.wind_force_on_n > 0.0;
  if (by_angle || by_force) {
    const Vector3 m = 0.5 * (vehicle_position(in.q, 1) + vehicle_position(in.q, 2));
    const bool hanging = m.z() - xi_l.z() > 0.25 * params_.cable_length_m;
    const bool above = (by_angle && deflection > params_.wind_deflection_on_rad) ||
                       (by_force && force_h > params_.wind_force_on_n);
    const bool below = (!by_angle || deflection < params_.wind_deflection_off_rad) &&
                       (!by_force || force_h < params_.wind_force_off_n);
    if (wind_side_ == 0.0 && hanging && above) {
      const double plus = wrap_angle(direction + 0.5 * std::numbers::pi);
      const double minus = wrap_angle(direction - 0.5 * std::numbers::pi);
      wind_side_ = std::abs(wrap_angle(fv.gamma2_rad - plus)) <= std::abs(wrap_angle(fv.gamma2_rad - minus)) ? 1.0
                                                                                                             : -1.0;
    } else if (wind_side_ != 0.0 && below) {
      wind_side_ = 0.0;
    }
  }
  return wind_side_ != 0.0;
}

void FormationController::heading_task(const ControllerInput& in, const FormationVariables& fv, bool across_wind,
                                       TaskSet& ts, ControllerTelemetry& tm, uint32_t& flags) {
  // Task 4: gamma2 and headings (eq. 17, errata 3, 4, 9).
  const ControllerParams& P = params_;
  const Vector8& q = in.q;
  const ReferenceSample& ref = in.reference;
  HeadingReference hr =
      heading_reference(ref.v_m_s, ref.a_m_s2, ref.j_m_s3, 0.25 * (P.d_min_m + P.d_max_m), P.v_ref_min_m_s);
  if (across_wind) {
    // Strong wind: the formation's axis across the wind (the side latched by wind_across) and
    // both noses into it, held steady (rates 0) while the payload follows the path below.
    flags |= kFlagWindAcross;
    const double into_wind = wrap_angle(tm.wind_direction_rad + std::numbers::pi);
    hr.formation_defined = true;
    hr.gamma2_rad = wrap_angle(tm.wind_direction_rad + wind_side_ * 0.5 * std::numbers::pi);
    hr.gamma2_rate_rad_s = 0.0;
    for (int i = 0; i < 2; ++i) {
      hr.vehicle_defined[i] = true;
      hr.psi_rad[i] = into_wind;
      hr.psi_rate_rad_s[i] = 0.0;
    }
  }
  double gamma2_ref = 0.0, gamma2_ref_rate = 0.0;
  if (hr.formation_defined) {
    gamma2_ref = hr.gamma2_rad;
    gamma2_ref_rate = hr.gamma2_rate_rad_s;
    gamma2_ref_held_ = gamma2_ref;
    gamma2_ref_valid_ = true;
  } else {
    // Heading undefined (reference at rest): hold the last defined reference; before any,
    // latch the current orientation so that the formation keeps it.
    flags |= kFlagReferenceHeadingHeld;
    if (!gamma2_ref_valid_) {
      gamma2_ref_held_ = fv.gamma2_rad;
      gamma2_ref_valid_ = true;
    }
    gamma2_ref = gamma2_ref_held_;
  }
  double psi_ref[2], psi_ref_rate[2] = {0.0, 0.0};
  for (int i = 0; i < 2; ++i) {
    const double psi_meas = q(i == 0 ? kPsi1 : kPsi2);
    if (hr.vehicle_defined[i]) {
      psi_ref[i] = hr.psi_rad[i];
      psi_ref_rate[i] = hr.psi_rate_rad_s[i];
      psi_ref_held_[static_cast<std::size_t>(i)] = psi_ref[i];
      psi_ref_valid_[static_cast<std::size_t>(i)] = true;
    } else {
      flags |= kFlagVehicleHeadingHeld;
      if (!psi_ref_valid_[static_cast<std::size_t>(i)]) {
        psi_ref_held_[static_cast<std::size_t>(i)] = wrap_angle(psi_meas);
        psi_ref_valid_[static_cast<std::size_t>(i)] = true;
      }
      psi_ref[i] = psi_ref_held_[static_cast<std::size_t>(i)];
    }
  }
  const double e_g2 = wrap_angle(fv.gamma2_rad - gamma2_ref);
  const double e_psi1 = wrap_angle(q(kPsi1) - psi_ref[0]);
  const double e_psi2 = wrap_angle(q(kPsi2) - psi_ref[1]);
  ts.J4.row(0) = fv.J_gamma2;
  ts.J4.row(1).setZero();
  ts.J4(1, kPsi1) = 1.0;  // erratum 2: J_psi1 = e4^T
  ts.J4.row(2).setZero();
  ts.J4(2, kPsi2) = 1.0;  // J_psi2 = e8^T
  ts.u4 = Vector3(gamma2_ref_rate - P.k_gamma2_1 * std::tanh(P.k_gamma2_2 * e_g2),  // erratum 3
                  psi_ref_rate[0] - P.k_psi1_1 * std::tanh(P.k_psi1_2 * e_psi1),
                  psi_ref_rate[1] - P.k_psi2_1 * std::tanh(P.k_psi2_2 * e_psi2));
  tm.gamma2_error_rad = e_g2;
  tm.psi_error_rad = {e_psi1, e_psi2};
  tm.gamma2_ref_rad = gamma2_ref;
  tm.psi_ref_rad = {psi_ref[0], psi_ref[1]};
}

Vector8 FormationController::combine_tasks(TaskSet& ts, ControllerTelemetry& tm, uint32_t& flags) const {
  // Minimum-norm task velocities and their combination (eq. 9, 13, 16, 17, 18).
  const ControllerParams& P = params_;
  const auto P1 = pseudo_inverse<1>(ts.J1, P.pinv);
  const auto P2 = pseudo_inverse<3>(ts.J2, P.pinv);
  const auto P3 = pseudo_inverse<2>(ts.J3, P.pinv);
  const auto P4 = pseudo_inverse<3>(ts.J4, P.pinv);
  const Vector8 v1 = P1.pinv * ts.u1;
  const Vector8 v2 = P2.pinv * ts.u2;
  const Vector8 v3 = P3.pinv * ts.u3;
  const Vector8 v4 = P4.pinv * ts.u4;
  ts.N1 = P1.projector;
  ts.N2 = P2.projector;
  ts.N3 = P3.projector;
  if (tm.active_obstacles > 0 && P1.rank == 0) flags |= kFlagObstacleGradientZero;
  if (P2.rank < 3) flags |= kFlagTask2RankDeficient;
  if (P3.rank < 2) flags |= kFlagTask3RankDeficient;
  if (P4.rank < 3) flags |= kFlagTask4RankDeficient;

  Vector8 v_c;
  if (P.combination == Combination::kNested) {
    // eq. (18)
    // Across a strong wind (wind_across latched) task 4 goes above task 3: otherwise the
    // minimum-norm answer to task 3's payload error turns the axis back along the wind
    // (eq. (4)'s payload moves with gamma2), which task 4 in task 3's null space cannot stop.
    const bool across = (flags & kFlagWindAcross) != 0u;
    const Vector8 inner3 = across ? Vector8(v4 + P4.projector * v3) : Vector8(v3 + ts.N3 * v4);
    const Vector8 inner2 = v2 + ts.N2 * inner3;
    v_c = v1 + ts.N1 * inner2;
  } else {
    // Strict priorities: each lower task is projected onto the null space of all higher ones.
    Eigen::Matrix<double, 4, 8> J12;
    J12 << ts.J1, ts.J2;
    Eigen::Matrix<double, 6, 8> J123;
    J123 << ts.J1, ts.J2, ts.J3;
    ts.N12 = pseudo_inverse<4>(J12, P.pinv).projector;
    if ((flags & kFlagWindAcross) != 0u) {
      // Across a strong wind task 4 above task 3 (as in the nested combination above).
      Eigen::Matrix<double, 7, 8> J124;
      J124 << ts.J1, ts.J2, ts.J4;
      ts.N123 = pseudo_inverse<7>(J124, P.pinv).projector;
      v_c = v1 + ts.N1 * v2 + ts.N12 * v4 + ts.N123 * v3;
    } else {
      ts.N123 = pseudo_inverse<6>(J123, P.pinv).projector;
      v_c = v1 + ts.N1 * v2 + ts.N12 * v3 + ts.N123 * v4;
    }
  }
  // Section 4.2: the printed shapes (C_12 is 3 x 1, C_34 is 3 x 2) are those of J_j J_i^+.
  tm.conflict_norm = {(ts.J2 * P1.pinv).norm(), (ts.J3 * P1.pinv).norm(), (ts.J4 * P1.pinv).norm(),
                      (ts.J3 * P2.pinv).norm(), (ts.J4 * P2.pinv).norm(), (ts.J4 * P3.pinv).norm()};
  tm.task_rank = {P1.rank, P2.rank, P3.rank, P4.rank};
  tm.v_task = {v1, v2, v3, v4};
  return v_c;
}

ControllerOutput FormationController::tick(const ControllerInput& in, TaskSet* tasks_out) {
  validate_input(in);
  ControllerOutput out;
  ControllerTelemetry& tm = out.telemetry;
  uint32_t flags = 0;
  tm.sample = sample_;
  const auto [f1c, f2c] = filter_forces(in, flags);

  // Formation variables, swing and payload model (Section 3.1, 3.2).
  const Vector8& q = in.q;
  const FormationVariables fv = formation_variables(q, limits_);
  if (fv.coincident) flags |= kFlagVehiclesCoincident;
  if (fv.d_m < params_.d_small_m) flags |= kFlagDistanceSmall;
  if (fv.stretch_limited) flags |= kFlagStretchLimit;
  if (fv.vertical_stack) flags |= kFlagVerticalStack;
  const SwingMeasurement sw =
      measure_swing(q, in.q_dot, in.payload_p_world_m, in.payload_v_world_m_s, fv, limits_);
  if (sw.undefined) flags |= kFlagSwingUndefined;
  const PayloadModel pm = payload_model(q, fv, sw.alpha_rad, sw.alpha_rate_rad_s);
  // A_l of eq. (5), or zero when the swing feed-forward is switched off. The task errors use
  // the measured payload.
  const Vector3 A_l = params_.swing_feedforward ? pm.A_l_m_s : Vector3::Zero();

  TaskSet ts;
  obstacle_task(in, pm, A_l, ts, tm);
  if (tm.active_obstacles > 0) flags |= kFlagObstacleActive;
  distance_task(params_, in, fv, pm, A_l, f1c, f2c, ts, tm);
  xy_task(params_, in, pm, A_l, swing_damping(in), ts, tm);
  heading_task(in, fv, wind_across(in, fv, tm), ts, tm, flags);
  out.v_c = combine_tasks(ts, tm, flags);

  tm.f_filtered_n = {f1c, f2c};
  tm.d_m = fv.d_m;
  tm.gamma1_rad = fv.gamma1_rad;
  tm.gamma2_rad = fv.gamma2_rad;
  tm.alpha_rad = sw.alpha_rad;
  tm.alpha_rate_rad_s = sw.alpha_rate_rad_s;
  tm.h_m = fv.h_m;
  tm.flags = flags;

  if (tasks_out) *tasks_out = ts;
  ++sample_;
  return out;
}

void FormationController::serialize_state(std::span<double> out) const {
  if (out.size() < state_size())
    throw std::invalid_argument("FormationController::serialize_state: buffer of " + std::to_string(out.size()) +
                                " doubles, need " + std::to_string(state_size()));
  std::size_t k = 0;
  out[k++] = static_cast<double>(sample_);
  out[k++] = static_cast<double>(window_count_);
  for (const auto* w : {&f1_window_, &f2_window_}) {
    int idx = (window_head_ - window_count_ + window_) % window_;
    for (int i = 0; i < window_; ++i) {
      if (i < window_count_) {
        out[k++] = (*w)[static_cast<std::size_t>(idx)];
        idx = idx + 1 == window_ ? 0 : idx + 1;
      } else {
        out[k++] = 0.0;
      }
    }
  }
  out[k++] = gamma2_ref_valid_ ? 1.0 : 0.0;
  out[k++] = gamma2_ref_held_;
  for (int i = 0; i < 2; ++i) {
    out[k++] = psi_ref_valid_[static_cast<std::size_t>(i)] ? 1.0 : 0.0;
    out[k++] = psi_ref_held_[static_cast<std::size_t>(i)];
  }
  out[k++] = swing_mean_valid_ ? 1.0 : 0.0;
  out[k++] = swing_mean_m_.x();
  out[k++] = swing_mean_m_.y();
  out[k++] = wind_mean_valid_ ? 1.0 : 0.0;
  out[k++] = wind_mean_n_.x();
  out[k++] = wind_mean_n_.y();
  out[k++] = wind_mean_n_.z();
  out[k++] = wind_side_;
}

std::vector<double> FormationController::state_vector() const {
  std::vector<double> v(state_size());
  serialize_state(v);
  return v;
}

}  // namespace tandem::controller
