// Test helper: the formation controller in closed loop with ideal (kinematic) vehicles.
//
// Controller samples j fall on the 1 ms steps k_j = floor(j * 1000 / rate_hz) (controller-
// notes, "Rates"); time is t = k_j * 1 ms, from integers. Between samples the vehicles hold
// the command exactly (KinematicFormation::step over k_{j+1} - k_j ms).
#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <functional>
#include <numbers>
#include <vector>

#include "tandem/controller/formation_controller.hpp"
#include "tandem/controller/reference_trajectory.hpp"
#include "tandem/kinematic/kinematic_formation.hpp"

namespace tandem::test {

using controller::ControllerInput;
using controller::ControllerOutput;
using controller::ControllerParams;
using controller::ControllerTelemetry;
using controller::FormationController;
using controller::ObstacleInput;
using controller::ReferenceSample;
using controller::Vector3;
using controller::Vector8;
using kinematic::KinematicFormation;
using kinematic::KinematicParams;
using kinematic::PayloadModelKind;
using kinematic::PayloadState;

/// Section 6 initial configuration: xi1 = [7, 2, 0.25], xi2 = [5, 2, 0.25], psi = 0.
inline Vector8 section6_q0() {
  Vector8 q;
  q << 7.0, 2.0, 0.25, 0.0, 5.0, 2.0, 0.25, 0.0;
  return q;
}

/// Section 6 obstacles at time t: the static one at [0, 0, 5] and the one circling at z = 11.
inline void section6_obstacles(double t_s, std::vector<ObstacleInput>* out, double period_s = 240.0) {
  out->resize(2);
  (*out)[0].p_world_m = Vector3(0.0, 0.0, 5.0);
  (*out)[0].v_world_m_s.setZero();
  const double w = 20.0 * std::numbers::pi / period_s, r2 = 0.9;
  (*out)[1].p_world_m = Vector3(r2 * std::cos(w * t_s), r2 * std::sin(w * t_s), 11.0);
  (*out)[1].v_world_m_s = Vector3(-r2 * w * std::sin(w * t_s), r2 * w * std::cos(w * t_s), 0.0);
}

/// The controller's input from the kinematic plant's measured state at one tick.
inline ControllerInput measured_input(const KinematicFormation& plant, const PayloadState& pay,
                                      const std::vector<ObstacleInput>& obstacles, const ReferenceSample& reference) {
  ControllerInput in;
  in.q = plant.q();
  in.q_dot = plant.q_dot();
  in.payload_p_world_m = pay.p_world_m;
  in.payload_v_world_m_s = pay.v_world_m_s;
  in.f1_n = pay.f1_n;
  in.f2_n = pay.f2_n;
  in.obstacles = obstacles;
  in.reference = reference;
  return in;
}

/// Prints a measured figure and records it as a test property (for the report).
inline void note(const std::string& key, double value) {
  ::testing::Test::RecordProperty(key, std::to_string(value));
  std::printf("  [measured] %s = %.6g\n", key.c_str(), value);
}

/// The largest of the payload's x, y and z tracking errors in one tick's telemetry.
inline double max_abs_xyz_error(const ControllerTelemetry& tm) {
  return std::max({std::abs(tm.xy_error_m[0]), std::abs(tm.xy_error_m[1]), std::abs(tm.altitude_error_m)});
}

struct LoopSample {
  int64_t j = 0;
  double t_s = 0.0;
  Vector8 q;
  PayloadState payload;
  ReferenceSample ref;
  const std::vector<ObstacleInput>* obstacles = nullptr;
  ControllerOutput out;
  const FormationController* controller = nullptr;
};

struct LoopConfig {
  ControllerParams params = ControllerParams::section6();
  KinematicParams kin{};
  PayloadModelKind model = PayloadModelKind::kHanging;
  Vector8 q0 = section6_q0();
  std::function<ReferenceSample(double)> reference;
  std::function<void(double, std::vector<ObstacleInput>*)> obstacles;  // empty = none
  std::function<kinematic::SwingState(double)> swing;                   // kGivenSwing only
  double duration_s = 240.0;
  int64_t rate_hz = 60;
};

/// Runs the loop and calls `on_sample` after every controller tick. Returns the tick count.
inline int64_t run_closed_loop(const LoopConfig& cfg, const std::function<void(const LoopSample&)>& on_sample) {
  FormationController ctrl(cfg.params);
  KinematicFormation plant(cfg.kin, cfg.q0, cfg.model);
  std::vector<ObstacleInput> obstacles;
  obstacles.reserve(static_cast<std::size_t>(cfg.params.max_obstacles));
  LoopSample s;
  int64_t j = 0;
  for (;; ++j) {
    const int64_t k = kinematic::controller_sample_step(j, cfg.rate_hz);
    const double t = static_cast<double>(k) * 1e-3;
    if (t > cfg.duration_s) break;
    if (cfg.model == PayloadModelKind::kGivenSwing && cfg.swing) plant.set_swing(cfg.swing(t));
    const PayloadState pay = plant.payload();
    obstacles.clear();
    if (cfg.obstacles) cfg.obstacles(t, &obstacles);
    const ControllerInput in = measured_input(plant, pay, obstacles, cfg.reference(t));
    s.j = j;
    s.t_s = t;
    s.q = plant.q();
    s.payload = pay;
    s.ref = in.reference;
    s.obstacles = &obstacles;
    s.out = ctrl.tick(in);
    s.controller = &ctrl;
    on_sample(s);
    const int64_t k_next = kinematic::controller_sample_step(j + 1, cfg.rate_hz);
    plant.step(s.out.v_c, static_cast<double>(k_next - k) * 1e-3);
  }
  return j;
}

}  // namespace tandem::test
