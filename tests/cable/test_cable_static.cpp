// Static equilibrium: two fixed joints 4 m apart at one height. The joint forces and the sag
// geometry after settling must match the analytic statics of the chain, which include the
// cables' own weight.
//
// Analytic reference (exact for the discrete model at rest, independent of the code under
// test): by symmetry each cable carries half the payload. The horizontal tension H is the
// same in every link of a cable; link j (j = 1 joint->node 1, ..., N+1 node N->payload)
// carries the vertical load below it, V_j = m_p g / 2 + (N - j + 1) m_l g, so its tension is
// T_j = sqrt(H^2 + V_j^2) and its length L + T_j / k. H follows from the horizontal closure
// sum_j (L + T_j/k) H / T_j = D / 2 (monotonic in H, solved by bisection). The joint force is
// (H, V_1) with V_1 = W / 2, W = (m_p + 2 N m_l) g.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "cable_test_support.hpp"

namespace tandem::cable::test {
namespace {

struct ChainStatics {
  double horizontal_tension_n = 0.0;
  double joint_tension_n = 0.0;
  double joint_vertical_n = 0.0;
  // Node positions relative to the joint, in the cable's plane: (horizontal towards the
  // payload, vertical up); index 0..N-1 nodes, N payload.
  std::vector<Eigen::Vector2d> nodes_m;
};

ChainStatics symmetric_chain_statics(const CableParams& p, double half_span_m) {
  const int n = p.masses_per_cable;
  const double g = p.gravity_m_s2;
  auto vertical_load = [&](int j) { return 0.5 * p.payload_mass_kg * g + (n - j + 1) * p.link_mass_kg * g; };
  auto closure = [&](double h) {
    double x = 0.0;
    for (int j = 1; j <= n + 1; ++j) {
      const double t = std::hypot(h, vertical_load(j));
      x += (p.spring_rest_length_m + t / p.spring_rate_n_m) * h / t;
    }
    return x;
  };
  double lo = 0.0, hi = 1e6;
  for (int it = 0; it < 300; ++it) {
    const double mid = 0.5 * (lo + hi);
    (closure(mid) < half_span_m ? lo : hi) = mid;
  }
  ChainStatics s;
  s.horizontal_tension_n = 0.5 * (lo + hi);
  s.joint_vertical_n = vertical_load(1);
  s.joint_tension_n = std::hypot(s.horizontal_tension_n, s.joint_vertical_n);
  Eigen::Vector2d at = Eigen::Vector2d::Zero();
  for (int j = 1; j <= n + 1; ++j) {
    const double v = vertical_load(j);
    const double t = std::hypot(s.horizontal_tension_n, v);
    const double len = p.spring_rest_length_m + t / p.spring_rate_n_m;
    at += len * Eigen::Vector2d(s.horizontal_tension_n / t, -v / t);
    s.nodes_m.push_back(at);
  }
  return s;
}

// Geometry: joints on the x axis, 4 m apart, 5 m above the ground.
const Eigen::Vector3d kJoint0(2.0, 0.0, 5.0);
const Eigen::Vector3d kJoint1(-2.0, 0.0, 5.0);

// Largest distance of the simulated nodes (of both cables) and payload from the analytic ones.
double max_geometry_error_m(const CableState& s, const ChainStatics& a) {
  double err = 0.0;
  for (int c = 0; c < kCableCount; ++c) {
    const Eigen::Vector3d j = c == 0 ? kJoint0 : kJoint1;
    const double towards = c == 0 ? -1.0 : 1.0;  // x direction from joint c to the payload
    for (int k = 1; k <= s.masses_per_cable + 1; ++k) {
      const int idx = k <= s.masses_per_cable ? s.node_index(c, k) : s.payload_index();
      const Eigen::Vector2d rel = a.nodes_m[k - 1];
      const Eigen::Vector3d expect = j + Eigen::Vector3d(towards * rel.x(), 0.0, rel.y());
      err = std::max(err, (s.p_world_m(idx) - expect).norm());
    }
  }
  return err;
}

// Sag: largest distance of a node of cable 0 from the straight chord joint -> payload.
double max_sag_m(const std::vector<Eigen::Vector3d>& nodes, const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  const Eigen::Vector3d u = (to - from).normalized();
  double sag = 0.0;
  for (const Eigen::Vector3d& q : nodes) {
    const Eigen::Vector3d r = q - from;
    sag = std::max(sag, (r - r.dot(u) * u).norm());
  }
  return sag;
}

double analytic_sag_m(const ChainStatics& a) {
  std::vector<Eigen::Vector3d> nodes;
  for (const Eigen::Vector2d& q : a.nodes_m) nodes.emplace_back(q.x(), 0.0, q.y());
  return max_sag_m(nodes, Eigen::Vector3d::Zero(), nodes.back());
}

double simulated_sag_m(const CableState& s) {
  std::vector<Eigen::Vector3d> nodes;
  for (int k = 1; k <= s.masses_per_cable; ++k) nodes.push_back(s.p_world_m(s.node_index(0, k)));
  return max_sag_m(nodes, kJoint0, s.p_world_m(s.payload_index()));
}

TEST(CableStatic, CoreEquilibriumSolveMatchesAnalyticStatics) {
  const CableModel model(table1());
  EquilibriumReport rep;
  const CableState s = hanging_equilibrium(model, {kJoint0, kJoint1}, {}, &rep);
  const ChainStatics a = symmetric_chain_statics(model.params(), 2.0);
  const JointStates js = fixed_joints(kJoint0, kJoint1);
  const double geo_err = max_geometry_error_m(s, a);
  std::printf("[static] solve: %d iterations, residual %.3g N; |F| = %.9f / %.9f N, analytic %.9f N; "
              "H analytic %.9f N; geometry error %.3g m\n",
              rep.iterations, rep.max_residual_n, model.joint_force(s, 0, js[0], 0).norm_n,
              model.joint_force(s, 1, js[1], 0).norm_n, a.joint_tension_n, a.horizontal_tension_n, geo_err);
  for (int c = 0; c < kCableCount; ++c) {
    EXPECT_NEAR(model.joint_force(s, c, js[c], 0).norm_n, a.joint_tension_n, 1e-6 * a.joint_tension_n);
  }
  EXPECT_LT(geo_err, 1e-6);
}

TEST(CableStatic, SettledJointForcesAndSagMatchAnalytic) {
  CableModel model(table1());
  const CableParams& p = model.params();
  const int n = p.masses_per_cable;
  const ChainStatics a = symmetric_chain_statics(p, 2.0);

  // Start away from equilibrium: both cables straight, every link exactly at rest length
  // (payload sqrt(4^2 - 2^2) m below the joints' midpoint), at rest. Gravity makes them sag
  // and stretch; air friction and the spring friction settle the motion.
  CableState s = CableState::zeros(n);
  const Eigen::Vector3d payload(0.0, 0.0, kJoint0.z() - std::sqrt(16.0 - 4.0));
  s.p_world_m(s.payload_index()) = payload;
  for (int c = 0; c < kCableCount; ++c) {
    const Eigen::Vector3d j = c == 0 ? kJoint0 : kJoint1;
    for (int k = 1; k <= n; ++k) s.p_world_m(s.node_index(c, k)) = j + (payload - j) * (double(k) / (n + 1));
  }
  const JointStates js = fixed_joints(kJoint0, kJoint1);
  const WindField calm;
  const int steps = 20000;  // 20 s
  StepOutputs out;
  for (int k = 0; k < steps; ++k) out = model.step(s, js, calm, k * kDtNs, kDtNs);

  const double w_n = (p.payload_mass_kg + 2 * n * p.link_mass_kg) * p.gravity_m_s2;
  const double geo_err = max_geometry_error_m(s, a);
  const double depth_sim = kJoint0.z() - s.p_world_m(s.payload_index()).z();
  const double depth_analytic = -a.nodes_m.back().y();
  const double sag_sim = simulated_sag_m(s), sag_analytic = analytic_sag_m(a);
  double max_speed = 0.0;
  for (int i = 0; i < s.mass_count(); ++i) max_speed = std::max(max_speed, s.v_world_m_s(i).norm());
  std::printf("[static] after %d s: |F0| = %.6f N, |F1| = %.6f N, analytic %.6f N (W/2 = %.6f N, H = %.6f N); "
              "Fz0 = %.6f N; payload depth %.6f m vs %.6f m; max sag %.6f m vs %.6f m; geometry error %.3g m; "
              "max speed %.3g m/s\n",
              steps / 1000, out.joint_force_at_end[0].norm_n, out.joint_force_at_end[1].norm_n, a.joint_tension_n,
              0.5 * w_n, a.horizontal_tension_n, out.joint_force_at_end[0].f_world_n.z(), depth_sim, depth_analytic,
              sag_sim, sag_analytic, geo_err, max_speed);

  for (int c = 0; c < kCableCount; ++c) {
    const JointForce f = model.joint_force(s, c, js[c], out.t_ns);
    EXPECT_NEAR(f.norm_n, a.joint_tension_n, 0.01 * a.joint_tension_n) << "cable " << c;
    // Vertical component: exactly half of the whole weight, cables included. The load pulls
    // the joint down: F_z = -W/2.
    EXPECT_NEAR(f.f_world_n.z(), -0.5 * w_n, 0.01 * 0.5 * w_n) << "cable " << c;
    EXPECT_NEAR(std::abs(f.f_world_n.x()), a.horizontal_tension_n, 0.01 * a.horizontal_tension_n) << "cable " << c;
  }
  // Sag geometry: payload depth to 1 mm, sag of the cable to 1 % of itself, every node to 1 mm.
  EXPECT_NEAR(depth_sim, depth_analytic, 1e-3);
  EXPECT_NEAR(sag_sim, sag_analytic, 0.01 * sag_analytic);
  EXPECT_LT(geo_err, 1e-3);
}

// The core's equilibrium is a state of rest of the dynamics for other joint placements too
// (unequal heights, one common point, a wide span, payload down on the ground): stepping the
// full model from it for 1 s moves no mass by more than a micrometre.
TEST(CableStatic, CoreEquilibriumIsAtRestForVariousJointPlacements) {
  CableModel model(table1());
  const std::array<std::array<Eigen::Vector3d, kCableCount>, 5> cases = {{
      {Eigen::Vector3d(2.0, 0.0, 5.0), Eigen::Vector3d(-2.0, 1.0, 3.0)},
      {Eigen::Vector3d(0.0, 0.0, 6.0), Eigen::Vector3d(0.0, 0.0, 6.0)},
      {Eigen::Vector3d(3.5, 0.0, 5.0), Eigen::Vector3d(-3.5, 0.0, 5.0)},
      {Eigen::Vector3d(2.0, 0.0, 2.0), Eigen::Vector3d(-2.0, 0.0, 2.0)},
      {Eigen::Vector3d(0.5, 0.3, 4.5), Eigen::Vector3d(-0.2, 0.1, 5.0)},
  }};
  const WindField calm;
  for (std::size_t n = 0; n < cases.size(); ++n) {
    EquilibriumReport rep;
    const CableState eq = hanging_equilibrium(model, cases[n], {}, &rep);
    CableState s = eq;
    const JointStates js = fixed_joints(cases[n][0], cases[n][1]);
    for (int k = 0; k < 1000; ++k) model.step(s, js, calm, k * kDtNs, kDtNs);
    double moved = 0.0;
    for (int i = 0; i < s.mass_count(); ++i) moved = std::max(moved, (s.p_world_m(i) - eq.p_world_m(i)).norm());
    std::printf("[static] placement %zu: %d iterations, residual %.3g N, payload z %.4f m, moved in 1 s %.3g m\n", n,
                rep.iterations, rep.max_residual_n, eq.p_world_m(eq.payload_index()).z(), moved);
    EXPECT_LT(moved, 1e-6) << "placement " << n;
  }
}

}  // namespace
}  // namespace tandem::cable::test
