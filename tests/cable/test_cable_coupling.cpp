// Coupling: the cable core coupled through exchanged hook states to a simple rigid mass
// (8 kg, held up by a spring-damper from a fixed point, the two joints 2 m either side of
// it) for 60 s. It must stay stable, and the payload must stay within 1 cm of a monolithic
// RK4 reference that integrates mass and cable together.
//
// Start: the coupled system in static equilibrium (cable from the core's solve; the anchor
// placed so the spring balances the mass and the load), then the mass and the cable moved
// rigidly by [0.2, 0.3, -0.1] m and released: the mass swings and bounces on its spring and
// drags the load along. Full Table 1 model (air friction and drag on), and the paper's
// 5.5 m/s wind blowing from t = 20 s to t = 40 s.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "cable_test_support.hpp"
#include "rigid_mass_coupling.hpp"

namespace tandem::cable::test {
namespace {

struct CoupledStart {
  RigidMassParams mass;
  RigidMassState mass_state;
  CableState cable;
};

CoupledStart coupled_start(const CableModel& model) {
  CoupledStart st;
  st.mass.mass_kg = 8.0;
  st.mass.gravity_m_s2 = model.params().gravity_m_s2;
  st.mass.anchor_spring.k_n_m = 2000.0;
  st.mass.anchor_spring.c_n_s_m = 2.0;
  st.mass.anchor_spring.rest_length_m = 1.0;
  st.mass.joint_offsets_m = {Eigen::Vector3d(2.0, 0.0, 0.0), Eigen::Vector3d(-2.0, 0.0, 0.0)};
  const Eigen::Vector3d p_mass(0.0, 0.0, 8.0);
  st.mass_state.p_world_m = p_mass;
  const CableState eq = hanging_equilibrium(model, {p_mass + st.mass.joint_offsets_m[0], p_mass + st.mass.joint_offsets_m[1]});
  const JointStates js = joints_of(st.mass, st.mass_state);
  // Anchor straight above, stretched to carry weight and load.
  Eigen::Vector3d load = Eigen::Vector3d::Zero();
  for (int c = 0; c < kCableCount; ++c) load += model.joint_force(eq, c, js[c], 0).f_world_n;
  const Eigen::Vector3d need = Eigen::Vector3d(0.0, 0.0, st.mass.mass_kg * st.mass.gravity_m_s2) - load;
  st.mass.anchor_world_m = p_mass + need.normalized() * (st.mass.anchor_spring.rest_length_m + need.norm() / st.mass.anchor_spring.k_n_m);
  // Disturbance: everything moved rigidly (the cable stays in its own equilibrium).
  const Eigen::Vector3d shift(0.2, 0.3, -0.1);
  st.mass_state.p_world_m += shift;
  st.cable = eq;
  for (int i = 0; i < st.cable.mass_count(); ++i) st.cable.p_world_m(i) += shift;
  return st;
}

WindField paper_wind_window() {
  WindField w;
  w.windows.push_back({20'000'000'000, 40'000'000'000, Eigen::Vector3d(5.5, 0.0, 0.0)});
  return w;
}

TEST(CableCoupling, ExchangedHookStatesTrackMonolithicReferenceFor60s) {
  CableModel model(table1());
  const CoupledStart st = coupled_start(model);
  const WindField wind = paper_wind_window();
  const double h_s = static_cast<double>(kDtNs) / 1e9;

  // Partitioned (Jacobi, exchanged states).
  RigidMassState mass_j = st.mass_state;
  CableState cable_j = st.cable;
  std::array<PointState, kCableCount> hooks = {cable_j.point(cable_j.node_index(0, 1)),
                                               cable_j.point(cable_j.node_index(1, 1))};
  // Monolithic reference.
  RigidMassState mass_m = st.mass_state;
  CableState cable_m = st.cable;
  const MonolithicRigidMassCable mono(model, st.mass);

  double max_payload_err = 0.0, max_mass_err = 0.0, max_force_err = 0.0, t_worst = 0.0;
  double payload_travel = 0.0, max_force = 0.0, max_end_estimate_err = 0.0;
  const Eigen::Vector3d payload0 = st.cable.p_world_m(st.cable.payload_index());
  bool finite = true;
  const int steps = 60000;
  for (int k = 0; k < steps && finite; ++k) {
    const int64_t t_ns = k * kDtNs;
    // Both sides step from the states exchanged at t_k (neither sees the other's new state).
    const JointStates joints_at_t = joints_of(st.mass, mass_j);
    const RigidMassState mass_next = step_rigid_mass(st.mass, model.spring(), mass_j, hooks, h_s);
    const StepOutputs out = model.step(cable_j, joints_at_t, wind, t_ns, kDtNs);
    mass_j = mass_next;
    hooks = out.hook;

    mono.step(mass_m, cable_m, wind, t_ns, kDtNs);

    finite = cable_j.flat.allFinite() && mass_j.p_world_m.allFinite() && cable_m.flat.allFinite();
    const Eigen::Vector3d pj = out.payload.p_world_m, pm = cable_m.p_world_m(cable_m.payload_index());
    const double e = (pj - pm).norm();
    if (e > max_payload_err) {
      max_payload_err = e;
      t_worst = (k + 1) * 1e-3;
    }
    max_mass_err = std::max(max_mass_err, (mass_j.p_world_m - mass_m.p_world_m).norm());
    const JointStates jm = joints_of(st.mass, mass_m);
    for (int c = 0; c < kCableCount; ++c) {
      const JointForce fj = model.joint_force(cable_j, c, joints_of(st.mass, mass_j)[c], out.t_ns);
      const JointForce fm = model.joint_force(cable_m, c, jm[c], out.t_ns);
      max_force_err = std::max(max_force_err, (fj.f_world_n - fm.f_world_n).norm());
      // What the cable reports for t_{k+1} (joint extrapolated) against the force at t_{k+1}
      // with the mass's true joint state (what the vehicle side evaluates next).
      max_end_estimate_err = std::max(max_end_estimate_err, (out.joint_force_at_end[c].f_world_n - fj.f_world_n).norm());
      max_force = std::max(max_force, fm.norm_n);
    }
    payload_travel = std::max(payload_travel, (pm - payload0).norm());
  }
  std::printf("[coupling] 60 s: max |payload - monolithic| = %.3g m (at t = %.3f s), max |mass - monolithic| = "
              "%.3g m, max joint-force difference %.3g N (peak force %.3f N); joint_force_at_end vs the force with the "
              "true joint state %.3g N; payload moved up to %.3f m from its start\n",
              max_payload_err, t_worst, max_mass_err, max_force_err, max_force, max_end_estimate_err, payload_travel);
  ASSERT_TRUE(finite);
  EXPECT_LT(max_payload_err, 0.01);
  // The motion is not trivial (the test would be empty if nothing moved).
  EXPECT_GT(payload_travel, 0.2);
}

// The force convention: the force the cable reports for the start of a step is exactly what
// the vehicle side computes in its first RK4 stage from the same exchanged states.
TEST(CableCoupling, ReportedStartForceEqualsVehicleSideStageOneForceBitForBit) {
  CableModel model(table1());
  const CoupledStart st = coupled_start(model);
  CableState cable = st.cable;
  RigidMassState mass = st.mass_state;
  std::array<PointState, kCableCount> hooks = {cable.point(cable.node_index(0, 1)), cable.point(cable.node_index(1, 1))};
  const WindField calm;
  for (int k = 0; k < 500; ++k) {
    const JointStates joints_at_t = joints_of(st.mass, mass);
    const RigidMassState mass_next = step_rigid_mass(st.mass, model.spring(), mass, hooks, 1e-3);
    const StepOutputs out = model.step(cable, joints_at_t, calm, k * kDtNs, kDtNs);
    for (int c = 0; c < kCableCount; ++c) {
      const Eigen::Vector3d vehicle_side = hook_force_on_joint(model.spring(), joints_at_t[c], hooks[c]);
      ASSERT_EQ(out.joint_force_at_start[c].t_ns, k * kDtNs);
      ASSERT_EQ(out.joint_force_at_end[c].t_ns, (k + 1) * kDtNs);
      for (int d = 0; d < 3; ++d) ASSERT_EQ(out.joint_force_at_start[c].f_world_n[d], vehicle_side[d]) << "step " << k;
    }
    mass = mass_next;
    hooks = out.hook;
  }
}

// Sequential (Gauss-Seidel) coupling: the mass steps first from the exchanged hooks, then the
// cable steps with the joints known at both ends of the step. It must track the monolithic
// reference as the Jacobi exchange does, and its end-of-step joint force is exactly the force
// the mass side sees next (no extrapolation error left).
TEST(CableCoupling, SequentialCouplingTracksMonolithicReferenceAndReportsTheTrueEndForce) {
  CableModel model(table1());
  const CoupledStart st = coupled_start(model);
  const WindField wind = paper_wind_window();
  RigidMassState mass = st.mass_state;
  CableState cable = st.cable;
  std::array<PointState, kCableCount> hooks = {cable.point(cable.node_index(0, 1)), cable.point(cable.node_index(1, 1))};
  RigidMassState mass_m = st.mass_state;
  CableState cable_m = st.cable;
  const MonolithicRigidMassCable mono(model, st.mass);
  double max_payload_err = 0.0, payload_travel = 0.0;
  const Eigen::Vector3d payload0 = st.cable.p_world_m(st.cable.payload_index());
  for (int k = 0; k < 60000; ++k) {
    const int64_t t_ns = k * kDtNs;
    const JointStates joints_at_t = joints_of(st.mass, mass);
    mass = step_rigid_mass(st.mass, model.spring(), mass, hooks, 1e-3);
    const JointStates joints_next = joints_of(st.mass, mass);
    const StepOutputs out = model.step_sequential(cable, joints_at_t, joints_next, wind, t_ns, kDtNs);
    hooks = out.hook;
    mono.step(mass_m, cable_m, wind, t_ns, kDtNs);
    ASSERT_TRUE(cable.flat.allFinite()) << "step " << k;
    for (int c = 0; c < kCableCount; ++c) {
      const JointForce truth = model.joint_force(cable, c, joints_next[c], out.t_ns);
      for (int d = 0; d < 3; ++d) ASSERT_EQ(out.joint_force_at_end[c].f_world_n[d], truth.f_world_n[d]) << "step " << k;
    }
    const Eigen::Vector3d pm = cable_m.p_world_m(cable_m.payload_index());
    max_payload_err = std::max(max_payload_err, (out.payload.p_world_m - pm).norm());
    payload_travel = std::max(payload_travel, (pm - payload0).norm());
  }
  std::printf("[coupling, sequential] 60 s: max |payload - monolithic| = %.3g m; payload moved up to %.3f m\n",
              max_payload_err, payload_travel);
  EXPECT_LT(max_payload_err, 0.01);
  EXPECT_GT(payload_travel, 0.2);
}

// A joint moving at constant velocity is its own extrapolation: the sequential step with the
// exact end state agrees with the Jacobi step to rounding.
TEST(CableCoupling, SequentialStepEqualsJacobiStepForConstantVelocityJoints) {
  CableModel model(table1());
  const CoupledStart st = coupled_start(model);
  CableState a = st.cable, b = st.cable;
  const WindField calm;
  for (int k = 0; k < 200; ++k) {
    JointStates j0, j1;
    for (int c = 0; c < kCableCount; ++c) {
      const Eigen::Vector3d v(0.4, -0.2 + 0.1 * c, 0.3);
      j0[c] = {st.mass_state.p_world_m + st.mass.joint_offsets_m[c] + v * (k * 1e-3), v};
      j1[c] = {st.mass_state.p_world_m + st.mass.joint_offsets_m[c] + v * ((k + 1) * 1e-3), v};
    }
    model.step(a, j0, calm, k * kDtNs, kDtNs);
    model.step_sequential(b, j0, j1, calm, k * kDtNs, kDtNs);
  }
  EXPECT_LT((a.flat - b.flat).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_GT((a.flat - st.cable.flat).cwiseAbs().maxCoeff(), 1e-3);  // it did move
}

TEST(CableCoupling, SequentialStepRejectsANonFiniteNextJoint) {
  CableModel model(table1());
  const CoupledStart st = coupled_start(model);
  CableState cable = st.cable;
  JointStates j0 = joints_of(st.mass, st.mass_state), j1 = j0;
  j1[1].v_world_m_s.x() = std::nan("");
  try {
    model.step_sequential(cable, j0, j1, WindField{}, 0, kDtNs);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("the next joint 1 state is not finite"), std::string::npos) << e.what();
  }
  EXPECT_EQ(cable.flat, st.cable.flat);  // untouched
}

}  // namespace
}  // namespace tandem::cable::test
