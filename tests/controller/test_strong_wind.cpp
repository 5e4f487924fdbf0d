// Task 4 in strong wind (ControllerParams::wind_force_on_n, wind_deflection_on_rad): the
// controller estimates the wind from the hook forces along the cables and turns the formation's
// axis across it.
//
// The payload here is quasi-static in a steady wind: the kinematic vehicles carry a point load
// (weight plus drag, a constant force) on two inextensible cables of length l, and the payload
// sits where that load pulls it furthest: on one cable when the other would have to push
// (the downwind cable slack), else on the circle of eq. (4) tilted towards the load. The cable
// tensions follow from the statics. This is kHanging of the kinematic core with the weight
// replaced by weight plus drag; a wind along the formation's axis is the case eq. (4) cannot
// follow (the payload moves along the axis, the upwind cable carries everything).
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "closed_loop.hpp"

namespace tandem::test {
namespace {

using controller::FigureEightReference;
using controller::kFlagWindAcross;
using controller::RhoSchedule;

struct WindPayload {
  Vector3 p_m = Vector3::Zero();
  double f1_n = 0.0, f2_n = 0.0;
};

/// Where the load (weight + drag, pulling the payload) holds the payload below x1, x2.
WindPayload hang_in_wind(const Vector3& x1, const Vector3& x2, double l, const Vector3& load_n) {
  const Vector3 g = load_n.normalized();
  const double L = load_n.norm();
  // One cable taut: the payload straight along the load from vehicle i; valid while the other
  // cable is not stretched. Of two valid ones the lower along the load.
  WindPayload best;
  bool found = false;
  for (int i = 1; i <= 2; ++i) {
    const Vector3& xi = i == 1 ? x1 : x2;
    const Vector3& xj = i == 1 ? x2 : x1;
    const Vector3 p = xi + l * g;
    if ((p - xj).norm() > l) continue;
    if (found && p.dot(g) <= best.p_m.dot(g)) continue;
    best = {p, i == 1 ? L : 0.0, i == 2 ? L : 0.0};
    found = true;
  }
  if (found) return best;
  // Both taut: the point of the circle (centre m, axis n, radius h) furthest along the load.
  const Vector3 m = 0.5 * (x1 + x2);
  const double d = (x2 - x1).norm();
  const Vector3 n = (x2 - x1) / d;
  const double h = std::sqrt(l * l - 0.25 * d * d);
  const Vector3 gp = g - g.dot(n) * n;
  const Vector3 p = m + h * gp.normalized();
  Eigen::Matrix<double, 3, 2> A;
  A.col(0) = (x1 - p) / l;
  A.col(1) = (x2 - p) / l;
  const Eigen::Vector2d T = A.colPivHouseholderQr().solve(-load_n);
  return {p, std::max(T(0), 0.0), std::max(T(1), 0.0)};
}

/// The load of a 2 kg payload and cables in a wind whose drag leans it `deflection_rad` from
/// the vertical towards the horizontal direction `towards`.
Vector3 wind_load(double deflection_rad, const Vector3& towards) {
  const double weight_n = 2.0 * 9.81;
  return weight_n * (std::tan(deflection_rad) * towards.normalized() - Vector3::UnitZ());
}

/// The load of a payload and cables of weight `weight_n` in a wind whose drag is `drag_n`
/// towards the horizontal direction `towards`.
Vector3 wind_load_n(double weight_n, double drag_n, const Vector3& towards) {
  return drag_n * towards.normalized() - weight_n * Vector3::UnitZ();
}

ControllerParams strong_wind_params() {
  ControllerParams p = ControllerParams::section6();
  p.swing_feedforward = false;       // as the scenarios (the payload here does not swing anyway)
  p.wind_force_on_n = 20.0;          // the scenarios' values (20 N on, 14 N off, 5 s mean,
  p.wind_force_off_n = 14.0;         // the angle criterion off)
  p.wind_deflection_on_rad = 0.0;
  p.wind_deflection_off_rad = 0.0;
  p.wind_mean_samples = 300;
  return p;
}

struct WindRun {
  double share_max = 0.0;      // largest f_i / (f1 + f2) after 40 s
  double gamma1_max_rad = 0.0;  // largest |gamma1| after 40 s
  double err_max_m = 0.0;      // largest payload tracking error after 40 s
  double gamma2_err_max_rad = 0.0;  // largest |gamma2 - gamma2*| after 40 s
  double first_across_s = -1.0;
  bool across_at_end = false;
  double gamma2_end_rad = 0.0, psi1_end_rad = 0.0;
};

/// The Section 6 figure-eight (rho 0.5) from an airborne start with the axis along +y, in a
/// steady wind along +y: along the formation's axis at the start.
WindRun run_in_wind(const ControllerParams& params, double deflection_rad, double duration_s = 120.0) {
  const FigureEightReference ref({}, RhoSchedule{0.5, 0.5, 190.0});
  KinematicParams kin;
  kin.ground_contact = false;
  Vector8 q0;
  const double h = std::sqrt(16.0 - 4.0);
  q0 << 6.0, 2.0, 2.0 + h, 0.0, 6.0, -2.0, 2.0 + h, 0.0;
  KinematicFormation plant(kin, q0, PayloadModelKind::kHanging);
  FormationController ctrl(params);
  const Vector3 load = wind_load(deflection_rad, Vector3::UnitY());
  const std::vector<ObstacleInput> none;
  WindRun out;
  Vector3 p_prev = hang_in_wind(q0.segment<3>(0), q0.segment<3>(4), 4.0, load).p_m;
  double t_prev = 0.0;
  for (int64_t j = 0;; ++j) {
    const int64_t k = kinematic::controller_sample_step(j, 60);
    const double t = static_cast<double>(k) * 1e-3;
    if (t > duration_s) break;
    const Vector8& q = plant.q();
    const WindPayload w = hang_in_wind(q.segment<3>(0), q.segment<3>(4), 4.0, load);
    ControllerInput in;
    in.q = q;
    in.q_dot = plant.q_dot();
    in.payload_p_world_m = w.p_m;
    in.payload_v_world_m_s = t > t_prev ? Vector3((w.p_m - p_prev) / (t - t_prev)) : Vector3::Zero();
    in.f1_n = w.f1_n;
    in.f2_n = w.f2_n;
    in.obstacles = none;
    in.reference = ref.sample(t);
    const ControllerOutput o = ctrl.tick(in);
    const ControllerTelemetry& tm = o.telemetry;
    const bool across = (tm.flags & kFlagWindAcross) != 0;
    if (across && out.first_across_s < 0.0) out.first_across_s = t;
    if (t >= 40.0) {
      out.share_max = std::max(out.share_max, std::max(w.f1_n, w.f2_n) / (w.f1_n + w.f2_n));
      out.gamma1_max_rad = std::max(out.gamma1_max_rad, std::abs(tm.gamma1_rad));
      out.err_max_m = std::max(out.err_max_m, max_abs_xyz_error(tm));
      out.gamma2_err_max_rad = std::max(out.gamma2_err_max_rad, std::abs(tm.gamma2_error_rad));
    }
    out.across_at_end = across;
    out.gamma2_end_rad = tm.gamma2_rad;
    out.psi1_end_rad = q(controller::kPsi1);
    p_prev = w.p_m;
    t_prev = t;
    const int64_t k_next = kinematic::controller_sample_step(j + 1, 60);
    plant.step(o.v_c, static_cast<double>(k_next - k) * 1e-3);
  }
  return out;
}

TEST(StrongWind, FormationTurnsAcrossAWindAlongItsAxisAndTheVehiclesShareTheDrag) {
  // Drag at 50 deg from the vertical (tan 50 deg x 19.6 N = 23 N, about what the cables and the
  // 1.5 kg payload feel at 45-50 km/h), along the formation's axis at the start. The paper's
  // task 4 keeps turning the formation with the path, so for part of every lap the wind runs
  // along its axis and one cable carries the whole load. Across the wind both cables carry it.
  const double deflection = 50.0 * std::numbers::pi / 180.0;
  const WindRun paper = run_in_wind(ControllerParams::section6(), deflection);
  const WindRun across = run_in_wind(strong_wind_params(), deflection);
  note("strong_wind_paper_share_max_after_40s", paper.share_max);
  note("strong_wind_paper_gamma1_max_after_40s_rad", paper.gamma1_max_rad);
  note("strong_wind_paper_err_max_after_40s_m", paper.err_max_m);
  note("strong_wind_across_first_latched_s", across.first_across_s);
  note("strong_wind_across_share_max_after_40s", across.share_max);
  note("strong_wind_across_gamma1_max_after_40s_rad", across.gamma1_max_rad);
  note("strong_wind_across_err_max_after_40s_m", across.err_max_m);
  note("strong_wind_across_gamma2_end_rad", across.gamma2_end_rad);
  note("strong_wind_across_gamma2_err_max_after_40s_rad", across.gamma2_err_max_rad);
  EXPECT_LT(paper.first_across_s, 0.0);  // off by default: the paper's task 4
  EXPECT_GT(paper.share_max, 0.95);      // along the wind one cable carries (nearly) all
  ASSERT_GE(across.first_across_s, 0.0);
  EXPECT_LT(across.first_across_s, 10.0);
  EXPECT_TRUE(across.across_at_end);
  // Across the wind the two share it. While latched task 4 is above task 3, so gamma2 holds
  // across (with task 4 below task 3 it wandered by up to 37 deg, the share reached 0.64 and
  // gamma1 0.59 rad): the share stays 0.50, gamma1 near 0. The price is task 3's: the payload
  // error is 0.79 m at worst against 0.59 m with the paper's task 4 (and 0.19 m with task 4
  // below task 3), because eq. (4)'s payload turns with the formation and task 3 now gets
  // only what gamma2 leaves.
  EXPECT_LT(across.share_max, 0.55);
  EXPECT_LT(across.gamma1_max_rad, 0.05);
  EXPECT_LT(across.gamma2_err_max_rad, 0.05);
  EXPECT_LT(across.err_max_m, 1.0);
  // The axis across the wind (+y): gamma2 = 0 or pi; the noses into it (-y).
  EXPECT_LT(std::abs(std::sin(across.gamma2_end_rad)), 0.05);
  EXPECT_NEAR(controller::wrap_angle(across.psi1_end_rad + 0.5 * std::numbers::pi), 0.0, 0.05);
}

TEST(StrongWind, LatchHasHysteresisAndAGustDoesNotEngageIt) {
  // Fixed vehicles 4 m apart along x; the load's drag pulls towards +y by a scheduled force.
  // The latch reads the drag in newtons, not the cable angle. 12 N on a light load (0.5 kg:
  // 68 deg from the vertical; about the figure-eight's 5.5 m/s gust, whose 5 s mean peaks at
  // 12.7 N) never engages it; 25 N on a heavy one (4 kg: 33 deg, below an angle latch's
  // 40 deg) engages it; 16 N (above the 14 N release) keeps it, 8 N releases it.
  ControllerParams p = strong_wind_params();
  FormationController ctrl(p);
  Vector8 q;
  q << 8.0, 0.0, 6.0, 0.0, 4.0, 0.0, 6.0, 0.0;
  const std::vector<ObstacleInput> none;
  auto phase = [&](double weight_n, double drag_n, int samples) {
    const WindPayload w =
        hang_in_wind(q.segment<3>(0), q.segment<3>(4), 4.0, wind_load_n(weight_n, drag_n, Vector3::UnitY()));
    ControllerInput in;
    in.q = q;
    in.payload_p_world_m = w.p_m;
    in.f1_n = w.f1_n;
    in.f2_n = w.f2_n;
    in.obstacles = none;
    in.reference.p_m = w.p_m;
    in.reference.v_m_s = Vector3(0.0, 0.2, 0.0);
    int latched = 0;
    ControllerTelemetry last;
    for (int i = 0; i < samples; ++i) {
      last = ctrl.tick(in).telemetry;
      if (last.flags & kFlagWindAcross) ++latched;
    }
    return std::make_pair(latched, last);
  };
  const double light_n = 0.5 * 9.81, heavy_n = 4.0 * 9.81;
  const auto [gust, gust_tm] = phase(light_n, 12.0, 1200);
  EXPECT_EQ(gust, 0);
  EXPECT_NEAR(gust_tm.wind_deflection_rad, std::atan2(12.0, light_n), 1e-3);
  EXPECT_NEAR(gust_tm.gamma2_ref_rad, -0.5 * std::numbers::pi, 1e-9);  // the path's (v* along +y)
  const auto [strong, strong_tm] = phase(heavy_n, 25.0, 1200);
  EXPECT_LT(strong_tm.wind_deflection_rad, 0.6);  // 33 deg: the angle alone would not engage
  EXPECT_GT(strong, 0);
  EXPECT_TRUE(strong_tm.flags & kFlagWindAcross);
  EXPECT_NEAR(strong_tm.wind_direction_rad, 0.5 * std::numbers::pi, 1e-6);  // downwind +y
  // Across the wind: the axis along x, on the side nearest the measured gamma2 = pi.
  EXPECT_NEAR(std::abs(strong_tm.gamma2_ref_rad), std::numbers::pi, 1e-9);
  EXPECT_NEAR(strong_tm.psi_ref_rad[0], -0.5 * std::numbers::pi, 1e-9);  // nose into the wind
  EXPECT_NEAR(strong_tm.psi_ref_rad[1], -0.5 * std::numbers::pi, 1e-9);
  const auto [kept, kept_tm] = phase(heavy_n, 16.0, 1200);
  EXPECT_EQ(kept, 1200);
  const auto [released, released_tm] = phase(heavy_n, 8.0, 1200);
  EXPECT_LT(released, 1200);
  EXPECT_FALSE(released_tm.flags & kFlagWindAcross);
}

}  // namespace
}  // namespace tandem::test
