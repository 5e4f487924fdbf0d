// The hook spring: the spring-damper between a vehicle's cable joint and the first cable node.
//
// Both the helicopter core and the cable core evaluate this one law, each against the other
// side's exchanged state (position and velocity at the start of the step, extrapolated
// linearly over the RK4 stage). Exchanging states instead of a held force is what keeps the
// 10 kN/m, 1 ms coupling stable (dds-runtime.md B.1.3). The same law is used between the
// cable's own masses.
#pragma once
#include <Eigen/Core>
#include <cmath>

namespace tandem::physics {

struct SpringDamperParams {
  double k_n_m = 10000.0;       // [N/m] spring stiffness
  double c_n_s_m = 0.2;         // [N s/m] damping on the whole relative velocity
  double rest_length_m = 0.1;   // [m]
  bool tension_only = false;    // true: a slack segment (r < L) exerts no spring force
};

/// A point's position and velocity, world frame.
struct PointState {
  Eigen::Vector3d p_world_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_world_m_s = Eigen::Vector3d::Zero();
};

/// The partner's state `tau_s` after the exchanged sample: p + v * tau (FMI-style output
/// derivative extrapolation), velocity held.
inline PointState extrapolate(const PointState& s, double tau_s) {
  return PointState{s.p_world_m + s.v_world_m_s * tau_s, s.v_world_m_s};
}

/// Force on point a from the segment a-b (cable-payload-model.md):
///   F_ab = -k (r - L) s / r - c (v_a - v_b),  s = p_a - p_b, r = |s|.
/// Point b receives -F_ab. At r = 0 the spring direction is undefined and only the damper acts.
inline Eigen::Vector3d spring_damper_force_on_a(const SpringDamperParams& prm, const Eigen::Vector3d& p_a,
                                                const Eigen::Vector3d& v_a, const Eigen::Vector3d& p_b,
                                                const Eigen::Vector3d& v_b) {
  const Eigen::Vector3d s = p_a - p_b;
  const double r = s.norm();
  Eigen::Vector3d f = -prm.c_n_s_m * (v_a - v_b);
  if (r > 0.0 && !(prm.tension_only && r < prm.rest_length_m)) {
    f -= prm.k_n_m * (r - prm.rest_length_m) / r * s;
  }
  return f;
}

/// [J] Elastic energy stored in the segment a-b, the potential of the spring part of
/// spring_damper_force_on_a: 1/2 k (r - L)^2, and 0 for a slack tension-only segment.
/// (Added for energy diagnostics; the damper has no potential.)
inline double spring_potential_energy_j(const SpringDamperParams& prm, const Eigen::Vector3d& p_a,
                                        const Eigen::Vector3d& p_b) {
  const double r = (p_a - p_b).norm();
  if (prm.tension_only && r < prm.rest_length_m) return 0.0;
  const double stretch_m = r - prm.rest_length_m;
  return 0.5 * prm.k_n_m * stretch_m * stretch_m;
}

/// The hook spring's force on the vehicle's joint: spring_damper_force_on_a with a = the joint
/// and b = node 1 of the cable (cable-payload-model.md "Coupling to the vehicles"). The vehicle
/// core evaluates it in each RK4 stage against node 1's exchanged state extrapolated to the
/// stage; the cable core applies minus it to node 1 and reports it. Argument order matters
/// for bit-identical results on both sides.
inline Eigen::Vector3d hook_force_on_joint(const SpringDamperParams& prm, const PointState& joint,
                                           const PointState& node1) {
  return spring_damper_force_on_a(prm, joint.p_world_m, joint.v_world_m_s, node1.p_world_m, node1.v_world_m_s);
}

}  // namespace tandem::physics
