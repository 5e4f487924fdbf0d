// The X-Cell .60 plant of helicopter-model.md (Sections 1-6): rigid body, main rotor with
// iterated inflow, lumped TPP flapping with the stabilizer bar, fuselage, stabilizer, fin, tail
// rotor (Option A derivatives), engine and rotor speed, servos; plus the project's skid ground
// contact, the hook-spring load at the joint and uniform wind.
//
// Consumes per step: State at t_k, the five servo commands held over the step, Environment
// {rho, g, wind_world}, HookInput {attached, cable node 1 state at t_k, spring parameters}, dt.
// Produces: State at t_k+dt and the mean load force applied over the step (world frame);
// world_outputs() turns a State into the world-frame (NWU / FLU) quantities a shell publishes.
//
// Internally the model works in NED/FRD exactly as the spec; every public output is in W.
#pragma once
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "tandem/common/hook_spring.hpp"
#include "tandem/helicopter/inflow.hpp"
#include "tandem/helicopter/params.hpp"

namespace tandem::helicopter {

/// Packed state layout (also the order of State::to_vector, entry 35 is lambda0_warm).
enum StateIndex : int {
  kPn = 0,          // p_N [m], 3
  kVb = 3,          // v_B = [u, v, w] [m/s], FRD, 3
  kQuat = 6,        // [q0, q1, q2, q3], body FRD -> NED, 4
  kWb = 10,         // [p, q, r] [rad/s], FRD, 3
  kA1 = 13,         // longitudinal flap [rad]
  kB1 = 14,         // lateral flap [rad]
  kOmega = 15,      // main-rotor speed [rad/s]
  kServoCol = 16,   // swash servo x1 [rad], x2 [rad/s], x3 [rad s]
  kServoLat = 19,
  kServoLon = 22,
  kServoTr = 25,    // tail servo x1 [rad], x2 [rad/s]
  kSkid = 27,       // 4 x bristle deflection (x_N, y_N) [m]
  kStateSize = 35
};
using StateVector = Eigen::Matrix<double, kStateSize, 1>;

/// The plant state (Section 1.1, 27 numbers) plus the ground-contact bristles (8) and the
/// inflow warm start carried from step to step (Section 3.2: algebraic memory, not integrated,
/// but part of the state so a restart from a State reproduces the run bit for bit).
struct State {
  StateVector x = StateVector::Zero();
  double lambda0_warm = 0.035;

  Eigen::Vector3d p_ned_m() const { return x.segment<3>(kPn); }
  Eigen::Vector3d v_body_frd_m_s() const { return x.segment<3>(kVb); }
  Eigen::Vector4d quat_ned_frd() const { return x.segment<4>(kQuat); }
  Eigen::Vector3d omega_body_frd_rad_s() const { return x.segment<3>(kWb); }
  double a1_rad() const { return x[kA1]; }
  double b1_rad() const { return x[kB1]; }
  double Omega_rad_s() const { return x[kOmega]; }

  /// 36 numbers: x[0..34] in StateIndex order, then lambda0_warm. For digests and logs.
  std::vector<double> to_vector() const;
  /// The same numbers into out[0 .. kPackedSize) (a digest per step without allocating).
  static constexpr int kPackedSize = kStateSize + 1;
  void pack(double* out) const;
  static State from_vector(const std::vector<double>& v);
};

/// Servo commands (Section 1.2), held over a step. The step saturates them to the ranges.
struct ServoInputs {
  double d_col_rad = 0;    // collective, [-0.183, 0.183]
  double d_lat_rad = 0;    // lateral cyclic, [-0.096, 0.096], + rolls right
  double d_lon_rad = 0;    // longitudinal cyclic, [-0.096, 0.096], + nose up
  double d_r_cmd_rad = 0;  // tail-rotor pitch command, [-0.38, 0.38], + nose right (NED)
  double d_t = 0;          // throttle [0, 1]
};
ServoInputs saturate(const Params& prm, const ServoInputs& in);

struct Environment {
  double rho_kg_m3 = 1.151;
  double g_m_s2 = 9.7917;
  Eigen::Vector3d wind_world_m_s = Eigen::Vector3d::Zero();  // W (NWU), held over the step
};

/// The main-rotor inflow constants of a parameter set (Section 3.2), as the model uses them.
InflowConstants inflow_constants(const Params& prm);

/// The cable's node 1 as exchanged at the start of the step, and the hook-spring law's
/// parameters. Not attached: no load force at all.
struct HookInput {
  bool attached = false;
  physics::PointState node1_world;
  physics::SpringDamperParams spring;
};

/// Per-evaluation intermediate values (Section 7.2 lists several of them for hover).
struct ModelDiagnostics {
  double mu = 0, mu_z = 0, lambda0 = 0, C_T = 0, T_mr_N = 0, V_imr_m_s = 0, C_Q = 0, Q_mr_N_m = 0;
  double K_lambda = 0, Z_fus_N = 0, Z_ht_N = 0, Y_tr_N = 0, Y_vf_N = 0, V_itr_m_s = 0, C_T_tr = 0, Q_tr_N_m = 0;
  double Q_e_N_m = 0, P_e_W = 0;
  Eigen::Vector3d load_force_world_n = Eigen::Vector3d::Zero();
  Eigen::Vector3d force_body_frd_n = Eigen::Vector3d::Zero();   // total X, Y, Z (without gravity)
  Eigen::Vector3d moment_body_frd_n_m = Eigen::Vector3d::Zero();  // total L, M, N
  double ground_normal_force_N = 0;  // sum over the contact points
  int inflow_iterations = 0;
};

/// Time derivative of the packed state (evaluation order of Section 3.14).
/// `cmd` must already be saturated; `lambda_start` is the inflow warm start; `tau_s` is the
/// stage time after t_k at which the hook's node 1 is extrapolated (p + v tau).
/// `extra_force_world_n` is a force held at the joint (trims and unit tests only; a held force
/// must never couple the cable, dds-runtime.md B.1.3).
StateVector state_derivative(const Params& prm, const StateVector& x, double lambda_start, const ServoInputs& cmd,
                             const Environment& env, const HookInput& hook, double tau_s,
                             const Eigen::Vector3d& extra_force_world_n = Eigen::Vector3d::Zero(),
                             ModelDiagnostics* diag = nullptr);

struct StepResult {
  State state;
  /// Load force on the joint, world frame, RK4-weighted mean of the four stage forces
  /// ((F1 + 2 F2 + 2 F3 + F4) / 6, i.e. the impulse the step applied divided by dt).
  Eigen::Vector3d load_force_world_n = Eigen::Vector3d::Zero();
};

/// One classic RK4 step (Section 5): commands saturated once, held; wind held; the hook spring
/// evaluated against node 1 extrapolated inside every stage; then the quaternion is normalised
/// and the skid bristles are projected onto their friction cones.
StepResult step(const Params& prm, const State& s, const ServoInputs& cmd, const Environment& env,
                const HookInput& hook, double dt_s = 0.001);

/// World-frame view of a state (Section 2.3), what a shell publishes and the adaptation stage reads.
struct Outputs {
  Eigen::Vector3d p_world_m = Eigen::Vector3d::Zero();       // CG, NWU
  Eigen::Vector3d v_world_m_s = Eigen::Vector3d::Zero();     // CG ground velocity, NWU
  Eigen::Vector4d q_world_body = Eigen::Vector4d(1, 0, 0, 0);  // [w, x, y, z], body FLU -> NWU
  Eigen::Vector3d omega_body_rad_s = Eigen::Vector3d::Zero();  // FLU
  double phi_rad = 0, theta_rad = 0;  // 3-2-1 roll, pitch in W/FLU (theta > 0 nose down)
  double psi_rad = 0;                 // world heading: from +x_W towards +y_W (CCW from above)
  Eigen::Vector3d joint_p_world_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d joint_v_world_m_s = Eigen::Vector3d::Zero();
  double rotor_speed_rad_s = 0;
  Eigen::Vector3d load_force_world_n = Eigen::Vector3d::Zero();  // as applied by the last step
  double ground_normal_force_N = 0;  // skid normal force (elastic + damping), 0 when airborne
  bool weight_on_skids = false;      // any skid point penetrates the ground
};
Outputs world_outputs(const Params& prm, const State& s,
                      const Eigen::Vector3d& load_force_world_n = Eigen::Vector3d::Zero());

/// Joint position / velocity (Section 6.1) in W.
physics::PointState joint_state_world(const Params& prm, const State& s);

/// Servo realisation (Section 3.12): output of the swash servo with states x1, x2, x3.
double swash_servo_output(const Params& prm, double x1, double x3);
/// A servo state at rest at command c (swash: x1 = c, x2 = 0, x3 = c / w_p; tail: x1 = c, x2 = 0).
void set_servos_at_rest(const Params& prm, const ServoInputs& cmd, StateVector& x);

/// A state and the held inputs that go with it.
struct InitialCondition {
  State state;
  ServoInputs inputs;
};

/// Resting on the skids at (x_world, y_world), heading psi_world, rotor idling: rotor at
/// `Omega_idle_rad_s` (default: Omega_nom) with flat collective and cyclic, throttle holding
/// the rotor speed and the tail pitch cancelling the yaw torque (both solved), skids carrying
/// the weight (static spring deflection, so the CG sits at skid height - m g / (4 k_n),
/// 0.25 m with the shipped parameters in the project environment).
InitialCondition initial_state_on_ground(const Params& prm, const Environment& env, double x_world_m, double y_world_m,
                                         double psi_world_rad, double Omega_idle_rad_s = -1.0);

}  // namespace tandem::helicopter
