// The stale-command failsafe (helicopter::PositionHold) on the core alone, without DDS: a
// helicopter flies a climbing, turning command with a load hanging on its hook, then its
// commands stop (what the async shell sees when they go stale past their 50 ms deadline) and
// the hold must bring it to rest and keep it there; when commands return it flies them again.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <optional>

#include "heli_test_util.hpp"
#include "tandem/helicopter/position_hold.hpp"

using namespace heli_test;

namespace {

/// A point-mass load on a long tension-only spring below the joint: a pendulum. Its figures are
/// one helicopter's share of the project's cable (table1.json: 40 links of 0.1 m, 10 kN/m each
/// in series = 250 N/m; 0.25 kg of cable and half the 1.5 kg payload), so it swings at the
/// cable's ~4 s period and pulls like it when the vehicle brakes. Integrated by RK4 with the
/// helicopter, coupled by exchanged states (the joint at t_k extrapolated inside the stages),
/// as the cable component does.
struct HangingLoad {
  physics::SpringDamperParams spring{250.0, 0.5, 3.9, true};
  double m_kg = 1.0;
  double cdA_m2 = 1.05 * 0.04;
  physics::PointState s;
  physics::PointState joint_at_k;

  void start_below(const Eigen::Vector3d& joint_world_m, double g) {
    s.p_world_m = joint_world_m + Eigen::Vector3d(0, 0, -(spring.rest_length_m + m_kg * g / spring.k_n_m));
    s.v_world_m_s.setZero();
  }
  Eigen::Vector3d acc(const physics::PointState& l, double tau, const Environment& env) const {
    const physics::PointState jt = physics::extrapolate(joint_at_k, tau);
    const Eigen::Vector3d F_joint = physics::hook_force_on_joint(spring, jt, l);
    const Eigen::Vector3d v_rel = l.v_world_m_s - env.wind_world_m_s;
    const Eigen::Vector3d drag = -0.5 * env.rho_kg_m3 * cdA_m2 * v_rel.norm() * v_rel;
    return (-F_joint + drag) / m_kg + Eigen::Vector3d(0, 0, -env.g_m_s2);
  }
  void step(double dt, const Environment& env) {
    const physics::PointState l0 = s;
    const Eigen::Vector3d k1v = acc(l0, 0, env), k1p = l0.v_world_m_s;
    const physics::PointState l1{l0.p_world_m + 0.5 * dt * k1p, l0.v_world_m_s + 0.5 * dt * k1v};
    const Eigen::Vector3d k2v = acc(l1, 0.5 * dt, env), k2p = l1.v_world_m_s;
    const physics::PointState l2{l0.p_world_m + 0.5 * dt * k2p, l0.v_world_m_s + 0.5 * dt * k2v};
    const Eigen::Vector3d k3v = acc(l2, 0.5 * dt, env), k3p = l2.v_world_m_s;
    const physics::PointState l3{l0.p_world_m + dt * k3p, l0.v_world_m_s + dt * k3v};
    const Eigen::Vector3d k4v = acc(l3, dt, env), k4p = l3.v_world_m_s;
    s.p_world_m = l0.p_world_m + dt / 6 * (k1p + 2 * k2p + 2 * k3p + k4p);
    s.v_world_m_s = l0.v_world_m_s + dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
  }
};

struct HoldRun {
  std::vector<double> t;
  std::vector<Outputs> y;
  std::vector<bool> holding;
  int64_t engaged_k = -1, released_k = -1;
};

/// Hover at 3 m with the load, fly `cmd` for `fly_s`, no commands for `hold_s`, then `cmd`
/// again for `resume_s`. The shell's order per 1 ms step: the hold picks the command, the stage
/// runs on even steps, the plant steps.
HoldRun fly_stop_resume(const VelocityCommand& cmd, double fly_s, double hold_s, double resume_s, const Environment& env,
                        const PositionHoldParams& hp = {}, const std::optional<VelocityCommand>& final_cmd = std::nullopt) {
  const Environment calm = project_env();
  const InitialCondition ic = initial_state_hover_trim(params(), calm, Eigen::Vector3d(0, 0, 3), 0.3);
  ClosedLoop cl(env, ic, ff_hover(calm));
  HangingLoad load;
  load.start_below(joint_state_world(params(), ic.state).p_world_m, env.g_m_s2);
  cl.hook_at = [&](int64_t, const State& s) {
    load.joint_at_k = joint_state_world(params(), s);
    return HookInput{true, load.s, load.spring};
  };
  PositionHold hold(cl.dt, hp);
  HoldRun r;
  const int64_t n_fly = static_cast<int64_t>(fly_s * 1000 + 0.5), n_hold = static_cast<int64_t>(hold_s * 1000 + 0.5);
  const int64_t n_all = n_fly + n_hold + static_cast<int64_t>(resume_s * 1000 + 0.5);
  for (int64_t k = 0; k < n_all; ++k) {
    const bool fresh = k < n_fly || k >= n_fly + n_hold;
    // final_cmd: a different command for the last 150 ms before the stop.
    const VelocityCommand& flown = final_cmd && k >= n_fly - 150 && k < n_fly ? *final_cmd : cmd;
    const VelocityCommand c = hold.command(fresh ? std::optional(flown) : std::nullopt, cl.outputs());
    if (hold.holding() && r.engaged_k < 0) r.engaged_k = k;
    if (!hold.holding() && r.engaged_k >= 0 && r.released_k < 0) r.released_k = k;
    r.t.push_back(cl.t());
    r.y.push_back(cl.advance(c));
    r.holding.push_back(hold.holding());
    load.step(cl.dt, env);
    EXPECT_TRUE(r.y.back().p_world_m.allFinite() && load.s.p_world_m.allFinite()) << "k " << k;
    if (!r.y.back().p_world_m.allFinite()) break;
  }
  return r;
}

/// Largest distance of the CG from its position at step `from`, over steps [from, to).
double moved(const HoldRun& r, int64_t from, int64_t to) {
  double m = 0;
  for (int64_t k = from; k < to; ++k) m = std::max(m, (r.y[k].p_world_m - r.y[from].p_world_m).norm());
  return m;
}

// The command the formation flies when the failsafe test stops the controller (figure-eight,
// 4 s in): climbing at 0.58 m/s, 0.4 m/s sideways, turning at 0.36 rad/s.
VelocityCommand climbing_turn() {
  VelocityCommand c;
  c.v_world_m_s = Eigen::Vector3d(0.2, 0.35, 0.58);
  c.psi_dot_rad_s = 0.36;
  return c;
}

}  // namespace

TEST(PositionHold, ContinuesTheLastCommandAndBrakesIt) {
  // Transition in: the first hold command is the last fresh one (the vehicle flies it), so the
  // stage's loops and its command feed-forward see no step; the reference then brakes it to
  // rest on a raised cosine.
  const InitialCondition ic = initial_state_hover_trim(params(), project_env(), Eigen::Vector3d(0, 0, 3), 0.3);
  Outputs y = world_outputs(params(), ic.state);
  PositionHold hold(0.001);
  VelocityCommand last;
  last.v_world_m_s = Eigen::Vector3d(0.2, -0.3, 0.5);
  last.psi_dot_rad_s = 0.36;
  EXPECT_EQ(hold.command(last, y).v_world_m_s, last.v_world_m_s);  // fresh: flown as it is
  EXPECT_FALSE(hold.holding());
  y.v_world_m_s = last.v_world_m_s;
  const VelocityCommand c = hold.command(std::nullopt, y);
  EXPECT_TRUE(hold.holding());
  EXPECT_LT((c.v_world_m_s - last.v_world_m_s).norm(), 1e-12);
  EXPECT_NEAR(c.psi_dot_rad_s, last.psi_dot_rad_s, 1e-12);
  // A raised cosine from v0 to rest in T peaks at pi |v0| / (2 T) = 1.2 m/s^2 and covers v0 T / 2.
  const double T = 3.14159265358979323846 * last.v_world_m_s.norm() / (2 * 1.2);
  EXPECT_LT((hold.rest_position_world_m() - (y.p_world_m + 0.5 * T * last.v_world_m_s)).norm(), 1e-12);
  // A vehicle that flies the reference is commanded exactly its own velocity: the position and
  // velocity corrections vanish on it.
  constexpr double kPi_ = 3.14159265358979323846;
  const Eigen::Vector3d p0 = y.p_world_m;
  const int n_half = static_cast<int>(T / 2 * 1000);
  for (int i = 1; i <= n_half; ++i) {  // the vehicle on the reference at t = i ms
    const double t = i * 1e-3;
    y.p_world_m = p0 + (0.5 * t + T / (2 * kPi_) * std::sin(kPi_ * t / T)) * last.v_world_m_s;
    y.v_world_m_s = 0.5 * (1 + std::cos(kPi_ * t / T)) * last.v_world_m_s;
    const VelocityCommand ci = hold.command(std::nullopt, y);
    EXPECT_LT((ci.v_world_m_s - y.v_world_m_s).norm(), 1e-9) << i;  // on the reference: no correction
  }
  EXPECT_TRUE(hold.holding());
  EXPECT_EQ(hold.engagements(), 1u);
}

TEST(PositionHold, BringsAClimbingTurningVehicleWithAHangingLoadToRestAndResumes) {
  // Bound: the DDS failsafe test (tests/integration/async_failsafe.sh) allows 0.1 m in the last
  // 0.5 s of a 2.5 s hold, for two vehicles on the real cable with sample delays. The vehicle
  // alone with its share of the load must do clearly better: 0.025 m, a mean speed under
  // 5 cm/s. (The hold before this design, a P loop on the engagement point, moved 0.042-0.045 m
  // here and 0.05-0.10 m in the DDS test; this one 0.005-0.007 m here, 0.003-0.007 m there.)
  for (const double wind_m_s : {0.0, 5.5}) {  // calm, and the figure-eight's wind window
    Environment env = project_env();
    env.wind_world_m_s = Eigen::Vector3d(wind_m_s, 0, 0);
    const HoldRun r = fly_stop_resume(climbing_turn(), 6.0, 2.5, 4.5, env);
    ASSERT_GE(r.engaged_k, 0);
    ASSERT_GE(r.released_k, 0);
    const int64_t e = r.engaged_k, b = r.released_k;
    // The failsafe test's windows: the whole hold, its last 0.5 s, 2.5 s after the release.
    const double held = moved(r, e, b), last = moved(r, b - 500, b), after = moved(r, b, b + 2500);
    double heading_last = 0;
    for (int64_t k = b - 500; k < b; ++k) heading_last = std::max(heading_last, std::fabs(std::remainder(r.y[k].psi_rad - r.y[b - 500].psi_rad, 2 * kPi)));
    std::printf("wind %.1f m/s: speed at engagement %.3f m/s; moved %.3f m while holding, %.4f m and %.4f rad in its last "
                "0.5 s, %.3f m in 2.5 s after the release; altitude %.3f -> %.3f m\n",
                wind_m_s, r.y[e].v_world_m_s.norm(), held, last, heading_last, after, r.y[e].p_world_m.z(), r.y[b - 1].p_world_m.z());
    EXPECT_LT(last, 0.025) << wind_m_s;
    EXPECT_LT(heading_last, 0.01) << wind_m_s;
    // Braking from 0.72 m/s at a 1.2 m/s^2 peak takes 0.42 m; the failsafe test allows 0.6 m.
    EXPECT_LT(held, 0.6) << wind_m_s;
    // Transition out: the vehicle takes up the command again as it did from the hover at the
    // start (the same step of the command): its velocity error 1-4 s after the release is
    // no larger than 1-4 s after the start, plus 0.02 m/s.
    EXPECT_GT(after, 1.0) << wind_m_s;
    for (int64_t s = 1; s <= 4; ++s) {
      const double err_resumed = (r.y[b + 1000 * s].v_world_m_s - climbing_turn().v_world_m_s).norm();
      const double err_start = (r.y[1000 * s].v_world_m_s - climbing_turn().v_world_m_s).norm();
      EXPECT_LT(err_resumed, err_start + 0.02) << wind_m_s << " m/s wind, " << s << " s after";
    }
  }
}

TEST(PositionHold, StopsAVehicleFarFromItsLastCommand) {
  // The commands stop 150 ms after the controller changed them: the vehicle is still far from
  // the last one. Slowed down (1.3 -> 0.3 m/s): the hold brakes from the last command, and the
  // leash keeps it from dragging the vehicle after a reference it could not follow. Sped up
  // (0.3 -> 1.3 m/s): the hold does not continue the acceleration, it brakes from the speed the
  // vehicle has. Either way the vehicle comes to rest within 1 m, and it is never faster than
  // at engagement by more than the 0.2 s its attitude needs to turn the acceleration round.
  VelocityCommand fast, slow;
  fast.v_world_m_s = Eigen::Vector3d(0.9, 0.9, 0.4);
  slow.v_world_m_s = Eigen::Vector3d(0.2, 0.2, 0.1);
  for (const bool slowing : {true, false}) {
    const HoldRun r = fly_stop_resume(slowing ? fast : slow, 6.0, 2.5, 0.0, project_env(), {}, slowing ? slow : fast);
    ASSERT_GE(r.engaged_k, 0);
    const int64_t e = r.engaged_k, b = static_cast<int64_t>(r.y.size());
    double vmax = 0;
    for (int64_t k = e; k < b; ++k) vmax = std::max(vmax, r.y[k].v_world_m_s.norm());
    const double held = moved(r, e, b), last = moved(r, b - 500, b);
    std::printf("%s: engaged at %.3f m/s: max speed %.3f m/s, moved %.3f m, %.4f m in the last 0.5 s\n",
                slowing ? "slowed to 0.3 m/s" : "sped up to 1.3 m/s", r.y[e].v_world_m_s.norm(), vmax, held, last);
    EXPECT_LT(vmax, r.y[e].v_world_m_s.norm() + 0.1) << slowing;
    EXPECT_LT(held, 1.0) << slowing;
    EXPECT_LT(last, 0.025) << slowing;
  }
}

TEST(PositionHold, HoldsPositionAltitudeAndHeadingFor20s) {
  // No creep once at rest: the stage's integrals and observer carry the load's pull and the
  // wind's drag. Over the last 15 s of a 20 s hold the CG stays within 0.05 m of where it was
  // 5 s in (a mean creep under 3.3 mm/s), the heading within 0.01 rad. What moves at all is the
  // stage's integrals settling after the stop (the zeros of its PI loops at Kvi/Kv = 0.056 1/s
  // and Kzi/Kz = 0.5 1/s): the hold leaves the stage's tuning alone, so lock-step is unchanged.
  for (const double wind_m_s : {0.0, 5.5}) {
    Environment env = project_env();
    env.wind_world_m_s = Eigen::Vector3d(wind_m_s, 0, 0);
    const HoldRun r = fly_stop_resume(climbing_turn(), 6.0, 20.0, 0.0, env);
    ASSERT_GE(r.engaged_k, 0);
    const int64_t from = r.engaged_k + 5000, to = static_cast<int64_t>(r.y.size());
    double heading = 0;
    for (int64_t k = from; k < to; ++k) heading = std::max(heading, std::fabs(std::remainder(r.y[k].psi_rad - r.y[from].psi_rad, 2 * kPi)));
    const double drift = moved(r, from, to);

    std::printf("wind %.1f m/s: %.4f m and %.4f rad in the last 15 s of a 20 s hold\n", wind_m_s, drift, heading);
    EXPECT_LT(drift, 0.05) << wind_m_s;
    EXPECT_LT(heading, 0.01) << wind_m_s;
  }
}
