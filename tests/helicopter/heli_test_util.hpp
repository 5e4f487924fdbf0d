// Shared helpers for the helicopter core tests: parameters, environments, a closed-loop
// runner (500 Hz adaptation on a 1 kHz plant, by integer step parity) and Jacobians.
#pragma once
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <functional>
#include <vector>

#include "tandem/helicopter/adaptation.hpp"
#include "tandem/helicopter/frames.hpp"
#include "tandem/helicopter/model.hpp"
#include "tandem/helicopter/trim.hpp"

namespace heli_test {
using namespace tandem::helicopter;
namespace physics = tandem::physics;
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

inline const Params& params() {
  static const Params p = load_params(default_params_path());
  return p;
}
inline const AdaptationGains& gains() {
  static const AdaptationGains g = load_adaptation_gains(default_adaptation_gains_path());
  return g;
}
/// The shipped gains with the load-force feed-forward switched on or off (gain and filter as shipped).
inline AdaptationGains gains_with_load_ff(bool enabled) {
  AdaptationGains g = gains();
  g.load_ff_enabled = enabled;
  return g;
}
inline Environment sea_level() { return Environment{1.225, 9.81, Eigen::Vector3d::Zero()}; }
inline Environment project_env() { return Environment{1.151, 9.7917, Eigen::Vector3d::Zero()}; }

/// Relative check with an absolute floor (for table values that are 0 or tiny).
inline ::testing::AssertionResult near_rel(double got, double want, double rel, double abs_floor) {
  const double tol = std::fmax(rel * std::fabs(want), abs_floor);
  if (std::fabs(got - want) <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "got " << got << ", want " << want << " (tol " << tol << ")";
}

/// One closed-loop sample record.
struct Sample {
  double t_s;
  Outputs y;
  ServoInputs u;
};

/// Closed loop: plant at dt, adaptation every `steps_per_update` steps (integer parity).
/// `command(t)` gives the world-frame velocity command; `env_at(t)` the environment;
/// `hook_at(k, state)` the hook input of step k (default: none).
struct ClosedLoop {
  const Params& P = params();
  Environment env;
  State state;
  AdaptationStage ad;
  ServoInputs u;
  double dt = 0.001;
  int steps_per_update = 2;
  int64_t k = 0;
  Eigen::Vector3d last_load = Eigen::Vector3d::Zero();
  std::function<HookInput(int64_t, const State&)> hook_at;

  ClosedLoop(const Environment& e, const InitialCondition& ic, const Feedforward& ff, const AdaptationGains& g = gains())
      : env(e), state(ic.state), ad(params(), g, ff), u(ic.inputs) {}

  Outputs outputs() const { return world_outputs(P, state, last_load); }

  /// Advance one plant step under `cmd`; returns the outputs at the start of the step.
  Outputs advance(const VelocityCommand& cmd) {
    const Outputs y = outputs();
    if (k % steps_per_update == 0) u = ad.update(cmd, y);
    const HookInput hook = hook_at ? hook_at(k, state) : HookInput{};
    const StepResult r = step(P, state, u, env, hook, dt);
    state = r.state;
    last_load = r.load_force_world_n;
    ++k;
    return y;
  }
  double t() const { return static_cast<double>(k) * dt; }
  /// Every number of the loop's state: the plant's, then the adaptation stage's.
  std::vector<double> full_state() const {
    std::vector<double> v = state.to_vector();
    const std::vector<double> i = ad.to_vector();
    v.insert(v.end(), i.begin(), i.end());
    return v;
  }
};

inline Feedforward ff_hover(const Environment& env) { return feedforward_from_trim(solve_trim(params(), env, {}), env); }

/// Reduced hover state for linear analysis (T6): [u v w p q r phi theta psi a1 b1 Omega],
/// servos at rest (their outputs equal the trim commands), throttle fixed.
using Vec12 = Eigen::Matrix<double, 12, 1>;
inline Vec12 reduced_derivative(const Params& P, const Environment& env, const TrimResult& trim, const Vec12& z) {
  State s = trim.state;
  s.x.segment<3>(kVb) = z.segment<3>(0);
  s.x.segment<3>(kWb) = z.segment<3>(3);
  s.x.segment<4>(kQuat) = quat_from_euler(z[6], z[7], z[8]);
  s.x[kA1] = z[9];
  s.x[kB1] = z[10];
  s.x[kOmega] = z[11];
  Params Pg = P;
  Pg.ground.enabled = false;
  Pg.inflow_tolerance = 1e-15;  // exact root: the Jacobian must not see the solver's stopping error
  Pg.inflow_max_iterations = 200;
  // Warm start at this point's root so the Jacobian is not polluted by the solver tolerance.
  ModelDiagnostics d;
  state_derivative(Pg, s.x, s.lambda0_warm, trim.inputs, env, HookInput{}, 0.0, Eigen::Vector3d::Zero(), &d);
  const StateVector xd = state_derivative(Pg, s.x, d.lambda0, trim.inputs, env, HookInput{}, 0.0, Eigen::Vector3d::Zero(), &d);
  const double phi = z[6], th = z[7];
  const double p = z[3], q = z[4], r = z[5];
  Vec12 out;
  out.segment<3>(0) = xd.segment<3>(kVb);
  out.segment<3>(3) = xd.segment<3>(kWb);
  out[6] = p + (q * std::sin(phi) + r * std::cos(phi)) * std::tan(th);
  out[7] = q * std::cos(phi) - r * std::sin(phi);
  out[8] = (q * std::sin(phi) + r * std::cos(phi)) / std::cos(th);
  out[9] = xd[kA1];
  out[10] = xd[kB1];
  out[11] = xd[kOmega];
  return out;
}
inline Vec12 reduced_trim_point(const TrimResult& t) {
  Vec12 z;
  z.setZero();
  z.segment<3>(0) = t.state.x.segment<3>(kVb);
  const Eigen::Vector3d e = euler_from_quat(t.state.x.segment<4>(kQuat));
  z.segment<3>(6) = e;
  z[9] = t.a1_rad;
  z[10] = t.b1_rad;
  z[11] = t.state.x[kOmega];
  return z;
}
inline Eigen::Matrix<double, 12, 12> hover_jacobian(const Params& P, const Environment& env, const TrimResult& t) {
  const Vec12 z0 = reduced_trim_point(t);
  Eigen::Matrix<double, 12, 12> A;
  for (int j = 0; j < 12; ++j) {
    const double h = 1e-5;
    Vec12 zp = z0, zm = z0;
    zp[j] += h;
    zm[j] -= h;
    A.col(j) = (reduced_derivative(P, env, t, zp) - reduced_derivative(P, env, t, zm)) / (2 * h);
  }
  return A;
}

}  // namespace heli_test
