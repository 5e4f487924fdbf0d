// A simple vehicle stand-in for coupling tests: a rigid body of mass M that only translates,
// hung from a fixed anchor by a spring-damper, carrying the two cable joints at fixed offsets.
//
// Two ways to integrate it with the cable:
//   - partitioned (what the components do, dds-runtime.md B.1.3 "jacobi_state"): the mass and
//     the cable each take one RK4 step from the states exchanged at t_k; the mass evaluates
//     the hook springs against node 1 extrapolated linearly (p + v tau), the cable against the
//     joints extrapolated the same way (CableModel::step);
//   - monolithic reference: one RK4 over [mass; cable] together, the hook springs evaluated
//     with both ends' actual stage states.
#pragma once
#include <Eigen/Core>
#include <array>
#include <tandem/cable/cable_model.hpp>
#include <tandem/common/hook_spring.hpp>

namespace tandem::cable::test {

struct RigidMassParams {
  double mass_kg = 8.0;
  Eigen::Vector3d anchor_world_m = Eigen::Vector3d::Zero();  // fixed point the spring hangs from
  tandem::physics::SpringDamperParams anchor_spring;          // a = the mass, b = the anchor
  std::array<Eigen::Vector3d, kCableCount> joint_offsets_m;   // joint i = p + offset i
  double gravity_m_s2 = 9.7917;
};

struct RigidMassState {
  Eigen::Vector3d p_world_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_world_m_s = Eigen::Vector3d::Zero();
};

inline JointStates joints_of(const RigidMassParams& m, const RigidMassState& s) {
  JointStates j;
  for (int c = 0; c < kCableCount; ++c) j[c] = PointState{s.p_world_m + m.joint_offsets_m[c], s.v_world_m_s};
  return j;
}

/// Acceleration of the mass given the force each cable exerts on its joint.
inline Eigen::Vector3d rigid_mass_acceleration(const RigidMassParams& m, const RigidMassState& s,
                                               const std::array<Eigen::Vector3d, kCableCount>& f_joint) {
  Eigen::Vector3d f = tandem::physics::spring_damper_force_on_a(m.anchor_spring, s.p_world_m, s.v_world_m_s,
                                                                m.anchor_world_m, Eigen::Vector3d::Zero());
  f.z() -= m.mass_kg * m.gravity_m_s2;
  for (int c = 0; c < kCableCount; ++c) f += f_joint[c];
  return f / m.mass_kg;
}

/// The mass's own RK4 step from t_k, with node 1 of each cable exchanged at t_k and
/// extrapolated inside each stage (the vehicle side of the partitioned coupling).
inline RigidMassState step_rigid_mass(const RigidMassParams& m, const tandem::physics::SpringDamperParams& hook,
                                      const RigidMassState& s0, const std::array<PointState, kCableCount>& hooks_at_t,
                                      double h_s) {
  auto deriv = [&](const RigidMassState& s, double tau_s) {
    std::array<Eigen::Vector3d, kCableCount> f;
    const JointStates j = joints_of(m, s);
    for (int c = 0; c < kCableCount; ++c) {
      const PointState node1 = tau_s == 0.0 ? hooks_at_t[c] : tandem::physics::extrapolate(hooks_at_t[c], tau_s);
      f[c] = hook_force_on_joint(hook, j[c], node1);
    }
    return RigidMassState{s.v_world_m_s, rigid_mass_acceleration(m, s, f)};
  };
  auto add = [](const RigidMassState& a, double k, const RigidMassState& d) {
    return RigidMassState{a.p_world_m + k * d.p_world_m, a.v_world_m_s + k * d.v_world_m_s};
  };
  const RigidMassState k1 = deriv(s0, 0.0);
  const RigidMassState k2 = deriv(add(s0, 0.5 * h_s, k1), 0.5 * h_s);
  const RigidMassState k3 = deriv(add(s0, 0.5 * h_s, k2), 0.5 * h_s);
  const RigidMassState k4 = deriv(add(s0, h_s, k3), h_s);
  RigidMassState out;
  out.p_world_m = s0.p_world_m + (h_s / 6.0) * (k1.p_world_m + 2.0 * k2.p_world_m + 2.0 * k3.p_world_m + k4.p_world_m);
  out.v_world_m_s =
      s0.v_world_m_s + (h_s / 6.0) * (k1.v_world_m_s + 2.0 * k2.v_world_m_s + 2.0 * k3.v_world_m_s + k4.v_world_m_s);
  return out;
}

/// Monolithic reference: one RK4 step of mass and cable together, from t_ns to t_ns + dt_ns.
class MonolithicRigidMassCable {
 public:
  MonolithicRigidMassCable(const CableModel& model, const RigidMassParams& m) : model_(model), m_(m) {}

  void step(RigidMassState& ms, CableState& cs, const WindField& wind, int64_t t_ns, int64_t dt_ns) const {
    const Eigen::Index n3 = 3 * cs.mass_count();
    const Eigen::Index n = 6 + 2 * n3;
    // y = [p_mass, v_mass, cable p, cable v]
    Eigen::VectorXd y(n);
    y << ms.p_world_m, ms.v_world_m_s, cs.flat;
    auto deriv = [&](const Eigen::VectorXd& yy, int64_t t_stage_ns) {
      Eigen::VectorXd dy(n);
      const RigidMassState s{yy.segment<3>(0), yy.segment<3>(3)};
      std::array<Eigen::Vector3d, kCableCount> f;
      dy.segment(6, n3) = yy.segment(6 + n3, n3);
      model_.accelerations(yy.data() + 6, yy.data() + 6 + n3, joints_of(m_, s), wind, t_stage_ns,
                           dy.data() + 6 + n3, &f);
      dy.segment<3>(0) = s.v_world_m_s;
      dy.segment<3>(3) = rigid_mass_acceleration(m_, s, f);
      return dy;
    };
    const double h = static_cast<double>(dt_ns) / 1e9;
    const int64_t half_ns = dt_ns / 2;
    const Eigen::VectorXd k1 = deriv(y, t_ns);
    const Eigen::VectorXd k2 = deriv(y + 0.5 * h * k1, t_ns + half_ns);
    const Eigen::VectorXd k3 = deriv(y + 0.5 * h * k2, t_ns + half_ns);
    const Eigen::VectorXd k4 = deriv(y + h * k3, t_ns + dt_ns);
    y += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    ms.p_world_m = y.segment<3>(0);
    ms.v_world_m_s = y.segment<3>(3);
    cs.flat = y.tail(2 * n3);
  }

 private:
  const CableModel& model_;
  RigidMassParams m_;
};

}  // namespace tandem::cable::test
