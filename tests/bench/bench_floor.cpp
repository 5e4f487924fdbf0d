// bench_floor: the compute floor of a lock-step run, for tests/bench/bench_speed.py.
//
//   bench_floor SCENARIO SECONDS [REPEATS]
//
// Runs the cores of the scenario's physics loop for SECONDS simulated seconds, called directly
// in one thread with plain structs: no executor, no transport, no component shell, no digest.
// Per 1 ms step: both helicopters (world_outputs, the 500 Hz adaptation on even steps, the
// RK4 step) and the cable (RK4 of the two 39-mass chains and the payload), Jacobi-coupled as
// in the run (each steps from the other's state at t_k); at the 60 Hz ticks the mission
// reference and the formation controller, whose commands the helicopters hold. Not included:
// the obstacle tracks (the controller sees none), the monitor and the wind component (the
// scenario's wind field is used directly). So the floor is what the physics and control of a
// run cost at the least; its states are not bit-identical to a run's (no obstacles).
//
// Prints one JSON line per repeat: {"steps", "wall_s", "rtf", "check"} where "check" is a sum
// over the final state (so the compiler cannot drop the work).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "tandem/cable/cable_initial_states.hpp"
#include "tandem/cable/cable_model.hpp"
#include "tandem/cable/cable_params.hpp"
#include "tandem/controller/controller_params.hpp"
#include "tandem/controller/formation_controller.hpp"
#include "tandem/controller/reference_trajectory.hpp"
#include "tandem/helicopter/adaptation.hpp"
#include "tandem/helicopter/model.hpp"
#include "tandem/helicopter/params.hpp"
#include "tandem/helicopter/trim.hpp"
#include "tandem/scenario/scenario.hpp"

namespace {

using namespace tandem;

constexpr int64_t kStepNs = 1'000'000;
constexpr uint64_t kControllerRateHz = 60;

bool controller_tick(uint64_t k) {
  // k is a tick iff it is floor(j * 1000 / 60) for some j (runtime::Schedule::at_rate(60)).
  const uint64_t j = ((k + 1) * kControllerRateHz - 1) / 1000;
  return (j * 1000) / kControllerRateHz == k;
}

double heading_rate(const Eigen::Vector4d& q, const Eigen::Vector3d& w_body) {
  const double qw = q[0], x = q[1], y = q[2], z = q[3];
  const double phi = std::atan2(2 * (qw * x + y * z), 1 - 2 * (x * x + y * y));
  const double theta = std::asin(std::clamp(2 * (qw * y - z * x), -1.0, 1.0));
  return (w_body[1] * std::sin(phi) + w_body[2] * std::cos(phi)) / std::max(std::cos(theta), 1e-6);
}

struct Vehicle {
  helicopter::Params params;
  helicopter::Environment env;
  helicopter::AdaptationStage adaptation;
  helicopter::HookInput hook;
  helicopter::State state;
  helicopter::ServoInputs servos;
  helicopter::VelocityCommand command;
  Eigen::Vector3d load_n = Eigen::Vector3d::Zero();
};

double run_once(const scenario::Scenario& sc, uint64_t steps, double* wall_s) {
  const nlohmann::json& eff = sc.effective;
  const helicopter::Params hp = helicopter::params_from_json(eff.at("helicopter").at("params"), "floor");
  const helicopter::Environment env{sc.air_density_kg_m3, sc.gravity_m_s2, Eigen::Vector3d::Zero()};
  const helicopter::AdaptationGains gains =
      helicopter::adaptation_gains_from_json(eff.at("helicopter").at("adaptation_gains"), "floor");
  const helicopter::Feedforward ff = helicopter::feedforward_from_trim(helicopter::solve_trim(hp, env), env);
  nlohmann::json cable_block = eff.at("cable");
  cable_block["gravity_m_s2"] = sc.gravity_m_s2;
  cable_block["air_density_kg_m3"] = sc.air_density_kg_m3;
  const cable::CableParams cp = cable::load_cable_params(cable_block, "floor");
  cable::CableModel cable_model(cp);

  std::vector<Vehicle> v;
  for (int i = 0; i < 2; ++i) {
    const auto& init = sc.vehicles[i];
    const auto ic = init.start == "hover" ? helicopter::initial_state_hover_trim(hp, env, init.p_world_m, init.psi_rad)
                                          : helicopter::initial_state_on_ground(hp, env, init.p_world_m.x(),
                                                                                init.p_world_m.y(), init.psi_rad);
    Vehicle veh{hp, env, helicopter::AdaptationStage(hp, gains, ff), {}, ic.state, ic.inputs, {}, {}};
    veh.hook.attached = true;
    veh.hook.spring = cable::spring_params(cp);
    v.push_back(std::move(veh));
  }
  cable::JointStates joints;
  for (int c = 0; c < 2; ++c) {
    const auto o = helicopter::world_outputs(hp, v[c].state, v[c].load_n);
    joints[c] = {o.joint_p_world_m, o.joint_v_world_m_s};
  }
  cable::CableState cs = sc.cable_initial == "hanging"
                             ? cable::hanging_equilibrium(cable_model, {joints[0].p_world_m, joints[1].p_world_m})
                             : cable::resting_on_ground(cable_model, {joints[0].p_world_m, joints[1].p_world_m},
                                                        sc.payload_initial_world_m.head<2>());
  std::array<physics::PointState, 2> hooks;
  for (int c = 0; c < 2; ++c) hooks[c] = cs.point(cs.node_index(c, 1));
  physics::PointState payload = cs.point(cs.payload_index());
  std::array<double, 2> force_norm_n{0, 0};

  controller::FormationController ctrl(controller::ControllerParams::from_json(eff.at("controller"), "floor"));
  const auto& r = sc.reference;
  const controller::FigureEightReference ref(controller::FigureEightParams{r.radius_m, r.period_s, r.z0_m, r.climb_m});

  const auto t0 = std::chrono::steady_clock::now();
  for (uint64_t k = 0; k < steps; ++k) {
    const int64_t t_ns = static_cast<int64_t>(k) * kStepNs;
    std::array<helicopter::Outputs, 2> out;
    for (int c = 0; c < 2; ++c) out[c] = helicopter::world_outputs(hp, v[c].state, v[c].load_n);
    if (controller_tick(k)) {
      controller::ControllerInput in;
      for (int c = 0; c < 2; ++c) {
        in.q.segment<3>(4 * c) = out[c].p_world_m;
        in.q[4 * c + 3] = out[c].psi_rad;
        in.q_dot.segment<3>(4 * c) = out[c].v_world_m_s;
        in.q_dot[4 * c + 3] = heading_rate(out[c].q_world_body, out[c].omega_body_rad_s);
      }
      in.payload_p_world_m = payload.p_world_m;
      in.payload_v_world_m_s = payload.v_world_m_s;
      in.f1_n = force_norm_n[0];
      in.f2_n = force_norm_n[1];
      const double t_s = static_cast<double>(k) * 1e-3;
      const auto s = ref.sample(t_s);
      in.reference.p_m = s.p_m;
      in.reference.v_m_s = s.v_m_s;
      in.reference.a_m_s2 = s.a_m_s2;
      in.reference.j_m_s3 = s.j_m_s3;
      in.reference.rho = sc.rho_at(t_s);
      const controller::ControllerOutput co = ctrl.tick(in);
      for (int c = 0; c < 2; ++c) {
        v[c].command.v_world_m_s = co.v_c.segment<3>(4 * c);
        v[c].command.psi_dot_rad_s = co.v_c[4 * c + 3];
      }
    }
    // Jacobi: the helicopters step from the hooks at t_k, the cable from the joints at t_k.
    for (int c = 0; c < 2; ++c) {
      Vehicle& veh = v[c];
      veh.hook.node1_world = hooks[c];
      if (helicopter::AdaptationStage::runs_on_step(static_cast<int64_t>(k))) veh.servos = veh.adaptation.update(veh.command, out[c]);
      veh.env.wind_world_m_s = sc.wind.at(out[c].p_world_m, t_ns);
      const helicopter::StepResult res = helicopter::step(hp, veh.state, veh.servos, veh.env, veh.hook, 1e-3);
      veh.state = res.state;
      veh.load_n = res.load_force_world_n;
      joints[c] = {out[c].joint_p_world_m, out[c].joint_v_world_m_s};
    }
    const cable::StepOutputs co = cable_model.step(cs, joints, sc.wind, t_ns, kStepNs);
    hooks = co.hook;
    payload = co.payload;
    for (int c = 0; c < 2; ++c) force_norm_n[c] = co.joint_force_at_end[c].norm_n;
  }
  *wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  double check = payload.p_world_m.sum();
  for (const Vehicle& veh : v)
    for (double x : veh.state.to_vector()) check += x;
  return check;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: bench_floor SCENARIO SECONDS [REPEATS]\n");
    return 2;
  }
  try {
    const double seconds = std::atof(argv[2]);
    const int repeats = argc > 3 ? std::atoi(argv[3]) : 1;
    if (!(seconds > 0) || repeats < 1) throw std::runtime_error("SECONDS must be > 0 and REPEATS >= 1");
    const scenario::Scenario sc = scenario::load_scenario(argv[1], {}, seconds);
    for (int i = 0; i < repeats; ++i) {
      double wall_s = 0;
      const double check = run_once(sc, sc.steps, &wall_s);
      std::printf("{\"steps\": %llu, \"wall_s\": %.6f, \"rtf\": %.3f, \"check\": %.17g}\n",
                  static_cast<unsigned long long>(sc.steps), wall_s, static_cast<double>(sc.steps) * 1e-3 / wall_s, check);
      std::fflush(stdout);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_floor: %s\n", e.what());
    return 1;
  }
  return 0;
}
