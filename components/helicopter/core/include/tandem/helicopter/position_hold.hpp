// The helicopter's failsafe when its velocity commands go stale (async runs): hold the position
// and altitude where the last command stopped applying (hover), and resume the commands when
// they return. dds-runtime.md B.2.2: "Autopilot goes to hover/hold after a deadline miss".
//
// A zero velocity command alone would let the vehicle drift with every disturbance (wind, the
// load); the hold closes a proportional loop on the held position instead, saturated so that
// the adaptation stage sees a velocity it can follow.
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <optional>

#include "tandem/helicopter/adaptation.hpp"

namespace tandem::helicopter {

class PositionHold {
 public:
  /// gain [1/s]: commanded velocity per metre of position error; max_speed_m_s: its bound.
  explicit PositionHold(double gain_1_s = 1.0, double max_speed_m_s = 1.0) : gain_(gain_1_s), max_speed_(max_speed_m_s) {}

  /// The command to fly this step: `fresh` when a fresh command arrived (it is flown and the
  /// hold released), none when commands are stale (the hold engages at `p_world_m`).
  VelocityCommand command(const std::optional<VelocityCommand>& fresh, const Eigen::Vector3d& p_world_m) {
    if (fresh) {
      hold_world_m_.reset();
      return *fresh;
    }
    if (!hold_world_m_) {
      hold_world_m_ = p_world_m;
      ++engagements_;
    }
    VelocityCommand c;
    c.v_world_m_s = gain_ * (*hold_world_m_ - p_world_m);
    const double speed = c.v_world_m_s.norm();
    if (speed > max_speed_) c.v_world_m_s *= max_speed_ / speed;
    c.psi_dot_rad_s = 0.0;
    return c;
  }
  bool holding() const { return hold_world_m_.has_value(); }
  const std::optional<Eigen::Vector3d>& held_position_world_m() const { return hold_world_m_; }
  /// How often the hold engaged since the start.
  unsigned engagements() const { return engagements_; }

 private:
  double gain_, max_speed_;
  std::optional<Eigen::Vector3d> hold_world_m_;
  unsigned engagements_ = 0;
};

}  // namespace tandem::helicopter
