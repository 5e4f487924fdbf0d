// Ideal (kinematic) vehicles and a payload model: the plant the formation controller can be
// run against without vehicle dynamics.
//
// Consumes: the velocity command v_c = [x1, y1, z1, psi1, x2, y2, z2, psi2]_dot (W, m/s and
// rad/s), held over each step of dt seconds (as a 60 Hz command is held between samples).
// Produces: the configuration q (8), its rate q_dot (= the held command), and the payload
// state (position, velocity, the force of the load on each vehicle, contact flags).
//
// Vehicles: q_dot = v_c exactly (Section 4.3's "perfect velocity tracking"); a held command
// integrates exactly, q(t + dt) = q(t) + v_c dt, headings wrapped to (-pi, pi].
//
// Payload models (no wind, no drag, no cable elasticity):
// - kHanging: quasi-static point load on two inextensible cables of length l from the
//   vehicles' centres: the lowest point of the intersection of the two balls |p - xi_i| <= l.
//   With both cables taut it is the lowest point of the circle of eq. (4) (alpha = 0 when the
//   vehicles are level); a cable goes slack when the other vehicle alone holds the load
//   lower. Tensions balance the weight (payload + cables) along the cables. This is the
//   "hanging load model" for the load-share task.
// - kGivenSwing: eq. (4) with a swing angle alpha(t) and rate supplied by the caller, and its
//   exact velocity (eq. 5 with controller-notes erratum 1). Tensions: the least-squares split
//   of the weight along the two cables (quasi-static).
// - kPendulum: eq. (4) with alpha from a damped pendulum about the vehicle axis, excited by
//   the midpoint's acceleration across the formation (velocity jumps at command changes).
// With ground contact on, a payload that would hang below ground_z rests on it (z = ground_z,
// cables slack, no load on the vehicles): the start of Section 6.
#pragma once
#include <Eigen/Core>
#include <cstdint>

namespace tandem::kinematic {

using Vector8 = Eigen::Matrix<double, 8, 1>;
using Vector3 = Eigen::Vector3d;

struct KinematicParams {
  double cable_length_m = 4.0;                  // [m] l
  double payload_mass_kg = 1.5;                 // [kg] Table 1 (controller-notes erratum 6)
  double cable_mass_kg = 2.0 * 39.0 * 0.0064;   // [kg] both cables, carried as part of the point load
  double gravity_m_s2 = 9.7917;                 // [m/s^2] project environment
  double ground_z_m = 0.0;                      // [m]
  bool ground_contact = true;
  double pendulum_damping_1_s = 0.2;            // [1/s] kPendulum only: alpha_ddot += -c alpha_dot
  double weight_n() const { return (payload_mass_kg + cable_mass_kg) * gravity_m_s2; }
};

enum class PayloadModelKind { kHanging, kGivenSwing, kPendulum };

struct SwingState {
  double alpha_rad = 0.0;         // angle of eq. (4)
  double alpha_rate_rad_s = 0.0;
};

struct PayloadState {
  Vector3 p_world_m = Vector3::Zero();
  Vector3 v_world_m_s = Vector3::Zero();
  Vector3 f1_world_n = Vector3::Zero();  // [N] force of the load on vehicle 1 (points to the payload)
  Vector3 f2_world_n = Vector3::Zero();
  double f1_n = 0.0;  // [N] |f1_world_n|
  double f2_n = 0.0;
  bool on_ground = false;
  bool cable1_taut = false;
  bool cable2_taut = false;
  bool overstretched = false;  // d > 2l: no payload position satisfies both cables
};

/// kHanging at configuration q moving with q_dot.
PayloadState hanging_payload(const Vector8& q, const Vector8& q_dot, const KinematicParams& p);

/// kGivenSwing / kPendulum: eq. (4) with the swing angle, velocity from eq. (5) (erratum 1).
PayloadState swing_payload(const Vector8& q, const Vector8& q_dot, const SwingState& swing,
                           const KinematicParams& p);

class KinematicFormation {
 public:
  KinematicFormation(const KinematicParams& params, const Vector8& q0, PayloadModelKind model);

  /// Holds v_c for dt_s seconds: q += v_c dt, q_dot = v_c; kPendulum integrates its swing.
  void step(const Vector8& v_c, double dt_s);

  /// kGivenSwing: the swing angle from now on (until the next call).
  void set_swing(const SwingState& swing) { swing_ = swing; }

  const Vector8& q() const { return q_; }
  const Vector8& q_dot() const { return q_dot_; }
  const SwingState& swing() const { return swing_; }
  /// Payload at the current q and q_dot.
  PayloadState payload() const;
  PayloadModelKind model() const { return model_; }
  const KinematicParams& params() const { return params_; }

 private:
  KinematicParams params_;
  PayloadModelKind model_;
  Vector8 q_;
  Vector8 q_dot_ = Vector8::Zero();
  SwingState swing_;
};

/// The step of a 1 ms physics clock at which controller sample j falls, for a controller
/// rate that need not divide 1 kHz: k_j = floor(j * 1000 / rate_hz) (controller-notes, "Rates").
inline int64_t controller_sample_step(int64_t j, int64_t rate_hz) { return (j * 1000) / rate_hz; }

}  // namespace tandem::kinematic
