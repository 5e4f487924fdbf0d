// Payload references with analytic derivatives, and the orientation references of task 4.
//
// Consumes: time t [s] (derive it from integer nanoseconds: t_s = double(t_ns) / 1e9, which is
// exact for whole seconds).
// Produces: ReferenceSample (position, velocity, acceleration, jerk, rho) for the Section 6
// figure-eight; HeadingReference (gamma2*, psi1*, psi2* and their rates) from any reference's
// velocity, acceleration and jerk (Section 4.1, task 4; controller-notes errata 4 and 9).
#pragma once
#include <Eigen/Core>
#include <cstdint>

#include "tandem/controller/types.hpp"

namespace tandem::controller {

/// One sample of the payload reference: xi*, its derivatives, and vehicle 1's load share.
struct ReferenceSample {
  Vector3 p_m = Vector3::Zero();       // [m] W
  Vector3 v_m_s = Vector3::Zero();     // [m/s]
  Vector3 a_m_s2 = Vector3::Zero();    // [m/s^2]
  Vector3 j_m_s3 = Vector3::Zero();    // [m/s^3]
  double rho = 0.5;                    // [-] vehicle 1's share of the load, in (0, 1)
};

/// Section 6: xi*(t) = [r cos(2 pi t/T), r sin(4 pi t/T), z0 + climb t/T].
struct FigureEightParams {
  double radius_m = 6.0;
  double period_s = 240.0;
  double z0_m = 2.0;
  double climb_m = 10.0;
};

/// Section 6: rho = 0.5, and 2/3 from t = 190 s ("the last 50 sec").
struct RhoSchedule {
  double rho_initial = 0.5;
  double rho_final = 2.0 / 3.0;
  double t_switch_s = 190.0;
  double at(double t_s) const { return t_s >= t_switch_s ? rho_final : rho_initial; }
};

class FigureEightReference {
 public:
  FigureEightReference() = default;
  explicit FigureEightReference(const FigureEightParams& p, const RhoSchedule& rho = {}) : p_(p), rho_(rho) {}
  /// Analytic position and its first three derivatives at t_s; rho from the schedule.
  ReferenceSample sample(double t_s) const;
  /// Same, from integer nanoseconds.
  ReferenceSample sample_ns(int64_t t_ns) const { return sample(static_cast<double>(t_ns) / 1e9); }
  const FigureEightParams& params() const { return p_; }
  const RhoSchedule& rho_schedule() const { return rho_; }

 private:
  FigureEightParams p_;
  RhoSchedule rho_;
};

/// Orientation references of task 4.
struct HeadingReference {
  double gamma2_rad = 0.0;        // atan2(y*_dot, x*_dot) + pi, wrapped (erratum 4)
  double gamma2_rate_rad_s = 0.0;
  double psi_rad[2] = {0.0, 0.0};         // atan2 of the desired x-y velocity of vehicles 1, 2
  double psi_rate_rad_s[2] = {0.0, 0.0};
  bool formation_defined = false;         // |v*_xy| >= v_min
  bool vehicle_defined[2] = {false, false};  // |p_i*_dot| >= v_min
};

/// Section 4.1, task 4, with vehicle 1 ahead: x_1* = x* + (D/2) v_hat, x_2* = x* - (D/2) v_hat,
/// v_hat the unit x-y reference velocity, D = half_spacing_m * 2 = (d_m + d_M)/2. The rates are
/// analytic: they use the reference's acceleration and jerk (erratum 9). Where a velocity is
/// shorter than v_min_m_s the angle is undefined; the function then reports it undefined and
/// leaves that angle and its rate at 0 (the controller holds its last valid value). The
/// offset D/2 v_hat moves only normal to v_hat, so |p_i*_dot| >= |v*_xy|: a vehicle heading is
/// defined whenever the formation heading is.
HeadingReference heading_reference(const Vector3& v_m_s, const Vector3& a_m_s2, const Vector3& j_m_s3,
                                   double half_spacing_m, double v_min_m_s);

}  // namespace tandem::controller
