// The helicopter's failsafe when its velocity commands go stale (async runs): bring the vehicle
// to rest and hold that position, altitude and heading (hover), and fly the commands again when
// they return. dds-runtime.md B.2.2: "Autopilot goes to hover/hold after a deadline miss".
//
// Consumes, every plant step (1 kHz): the fresh command if there is one (none while stale) and
// the vehicle's measured Outputs. Produces the VelocityCommand for the adaptation stage.
//
// Why it is shaped like this (core README, "Position hold (the async failsafe)", with the measurements):
// - The vehicle is moving when the commands stop (the formation climbs at ~0.6 m/s and turns).
//   Holding the point of engagement made it overshoot by its stopping distance and swing back
//   through the stage's slow velocity loop (Kv 0.9 1/s); the swing was still going at the end
//   of a 2.5 s hold. So the hold continues the last command (the stage sees no step; never
//   faster than the vehicle goes now) and brakes it to rest on a raised cosine (smooth
//   deceleration, no step in the acceleration the stage is asked for), and feeds back the
//   vehicle's error to that reference.
// - The feedback is on position AND velocity: the velocity term raises the stage's velocity
//   gain while holding (Kv (1 + damping)), which damps the braking transient; the position term
//   pulls out what is left. The vertical position gain is higher, because the stage's climb
//   integral still carries the climb's collective when the hold engages and unwinds slowly
//   (its PI zero at Kzi/Kz = 0.5 1/s): the stiffer loop keeps that excursion small.
// - The reference never runs more than leash_m from the vehicle, so a vehicle that cannot follow
//   it (far from its last command at engagement) is not dragged after it.
// - The stage's integrals, load feed-forward and disturbance observer run on across the
//   transitions and carry the load's pull and the wind's drag: the hold needs no integral.
// - The heading is held too (the same braking reference on the yaw rate): a zero yaw-rate
//   command alone leaves the rate loop's offset, and a turning vehicle would turn on.
// Everything is a function of the step count since engagement: no clock. Lock-step runs never
// call it (their commands are never stale), so it changes no digest.
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>

#include "tandem/helicopter/adaptation.hpp"
#include "tandem/helicopter/model.hpp"

namespace tandem::helicopter {

/// Chosen on the core (tests/helicopter/test_position_hold.cpp) and checked in the DDS
/// failsafe test; the sweep is in the core README, "Position hold (the async failsafe)".
struct PositionHoldParams {
  double braking_m_s2 = 1.2;          // peak deceleration of the braking reference
  double gain_1_s = 1.0;              // horizontal: commanded velocity per metre of position error
  double vertical_gain_1_s = 3.0;     // the same, vertical
  double damping = 1.0;               // horizontal: commanded velocity per m/s of velocity error
  double vertical_damping = 1.0;      // the same, vertical
  double leash_m = 0.1;               // the reference is kept within this of the vehicle
  double max_correction_m_s = 1.0;    // bound of the feedback's velocity correction
  double yaw_braking_rad_s2 = 1.0;    // peak deceleration of the heading reference's rate
  double heading_gain_1_s = 1.0;      // commanded yaw rate per radian of heading error
  double max_yaw_correction_rad_s = 0.5;
};

class PositionHold {
 public:
  /// step_s: the period at which command() is called (the plant step).
  explicit PositionHold(double step_s, const PositionHoldParams& p = {}) : dt_(step_s), p_(p) {}

  /// The command to fly this step: `fresh` when a fresh command arrived (it is flown and the
  /// hold released), none when commands are stale (the hold engages where the vehicle is).
  VelocityCommand command(const std::optional<VelocityCommand>& fresh, const Outputs& y) {
    if (fresh) {
      engaged_ = false;
      last_ = *fresh;
      return *fresh;
    }
    if (!engaged_) engage(y);
    const double t = static_cast<double>(steps_++) * dt_;
    // Braking reference: rate and position of a raised-cosine stop from the engagement state.
    const auto brake = [t](double T, double& rate_scale, double& dist_scale) {
      if (t >= T) {
        rate_scale = 0.0;
        dist_scale = 0.5 * T;
      } else {
        rate_scale = 0.5 * (1.0 + std::cos(kPi * t / T));
        dist_scale = 0.5 * t + T / (2.0 * kPi) * std::sin(kPi * t / T);
      }
    };
    double vs = 0, ps = 0, rs = 0, hs = 0;
    brake(t_stop_, vs, ps);
    brake(t_yaw_stop_, rs, hs);
    VelocityCommand c;
    Eigen::Vector3d e_p = p0_ + ps * v0_ + leash_shift_ - y.p_world_m;
    if (e_p.norm() > p_.leash_m) {
      // The reference is dragged along, never more than leash_m from the vehicle.
      const Eigen::Vector3d excess = e_p * (1.0 - p_.leash_m / e_p.norm());
      leash_shift_ -= excess;
      e_p -= excess;
    }
    const Eigen::Vector3d e_v = vs * v0_ - y.v_world_m_s;
    Eigen::Vector3d corr;
    corr.head<2>() = p_.gain_1_s * e_p.head<2>() + p_.damping * e_v.head<2>();
    corr.z() = p_.vertical_gain_1_s * e_p.z() + p_.vertical_damping * e_v.z();
    if (corr.norm() > p_.max_correction_m_s) corr *= p_.max_correction_m_s / corr.norm();
    c.v_world_m_s = vs * v0_ + corr;
    const double e_psi = std::remainder(psi0_ + hs * r0_ - y.psi_rad, 2.0 * kPi);
    c.psi_dot_rad_s = rs * r0_ + std::clamp(p_.heading_gain_1_s * e_psi, -p_.max_yaw_correction_rad_s, p_.max_yaw_correction_rad_s);
    return c;
  }
  bool holding() const { return engaged_; }
  /// Where the reference comes to rest (W, m); meaningful while holding.
  Eigen::Vector3d rest_position_world_m() const { return p0_ + 0.5 * t_stop_ * v0_ + leash_shift_; }
  /// How often the hold engaged since the start.
  unsigned engagements() const { return engagements_; }

 private:
  static constexpr double kPi = 3.14159265358979323846;
  void engage(const Outputs& y) {
    engaged_ = true;
    ++engagements_;
    steps_ = 0;
    p0_ = y.p_world_m;
    leash_shift_.setZero();
    // Continue the last command, but never faster than the vehicle goes now: a failsafe that
    // stops must not speed a vehicle up that was still accelerating towards its command.
    const double s_cmd = last_.v_world_m_s.norm(), s_now = y.v_world_m_s.norm();
    v0_ = s_cmd > s_now ? Eigen::Vector3d(last_.v_world_m_s * (s_now / s_cmd)) : last_.v_world_m_s;
    // A raised cosine from speed v0 to rest in T peaks at the deceleration pi v0 / (2 T).
    t_stop_ = kPi * v0_.norm() / (2.0 * p_.braking_m_s2);
    psi0_ = y.psi_rad;
    r0_ = last_.psi_dot_rad_s;
    t_yaw_stop_ = kPi * std::fabs(r0_) / (2.0 * p_.yaw_braking_rad_s2);
  }

  double dt_;
  PositionHoldParams p_;
  bool engaged_ = false;
  VelocityCommand last_;  // the last fresh command (zero before the first)
  int64_t steps_ = 0;
  Eigen::Vector3d p0_ = Eigen::Vector3d::Zero(), v0_ = Eigen::Vector3d::Zero(), leash_shift_ = Eigen::Vector3d::Zero();
  double t_stop_ = 0, psi0_ = 0, r0_ = 0, t_yaw_stop_ = 0;
  unsigned engagements_ = 0;
};

}  // namespace tandem::helicopter
