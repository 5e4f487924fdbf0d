// The cable and payload dynamics (cable-payload-model.md; paper Section 5.2, Table 1).
//
// Consumes, per 1 ms step k -> k+1:
//   - the chain state at t_k (CableState, world frame W),
//   - the two joints' states at t_k as exchanged by the vehicles (PointState, W): joint i is
//     the spherical joint under vehicle i, the "a" end of cable i's first spring,
//   - the wind field (WindField), evaluated at every mass at every RK4 stage time,
//   - t_k in integer nanoseconds and the step dt in integer nanoseconds.
// Produces: the chain state at t_{k+1} and StepOutputs (hook states, forces on the joints,
//   payload state and ground flag). node positions for viewing: viewing_polylines().
//
// Forces on every mass: every spring-damper (tandem::physics::spring_damper_force_on_a, the
// hook spring joint -> node 1 included), gravity -m g e_z, air friction -c_air v_rel and
// quadratic drag -1/2 rho c_d A |v_rel| v_rel on v_rel = v - w(p, t) (eq. 21), and below the
// ground plane repulsion, horizontal friction and (moving down only) absorption. The payload
// uses the derived, scaled constants (DerivedConstants).
//
// Coupling (dds-runtime.md B.1.3, "jacobi_state"): inside RK4 stage s (offset tau_s = 0,
// dt/2, dt/2, dt) the joint is taken as extrapolate(joint(t_k), tau_s) = p + v tau_s with v
// held -- never a held force. The vehicle side evaluates the same law against node 1's
// exchanged state (StepOutputs::hook) extrapolated the same way. With sequential
// (Gauss-Seidel) coupling the vehicles step first and step_sequential() takes the joints at
// t_k and t_{k+1}.
//
// FORCE-REPORTING CONVENTION. The force "on joint i" is always
//     F_i = spring_damper_force_on_a(spring_params(prm), p_joint, v_joint, p_node1, v_node1)
// i.e. the first spring's F_ab with a = joint_i, b = node 1 of cable i: the pull of the load
// on vehicle i, in W, in newtons (cable-payload-model.md "Coupling to the vehicles").
// StepOutputs carries it at two instants, each stamped with its t_ns:
//   joint_force_at_start: at t_k, with the joint state exactly as passed to step() (the
//       exchanged sample, not extrapolated) and node 1 at t_k. This is the force of the
//       cable's RK4 stage 1 and equals what a vehicle computes in ITS stage 1 of the same
//       step from the same exchanged states, hook_force_on_joint(prm, joint(t_k), hook(t_k))
//       (bit for bit; a vehicle that extrapolates with tau = 0 can at most flip the sign of
//       a zero). Both sides agree on it exactly. Stamped t_k: it belongs to frame k.
//   joint_force_at_end: at t_{k+1}, with node 1 at t_{k+1} and the joint extrapolated to
//       t_{k+1} (p + v dt, v held; the joint state of the cable's RK4 stage 4). It differs
//       from what the vehicle will evaluate at the start of step k+1 (with its true joint
//       state at t_{k+1}) by the extrapolation error, O(dt^2 a_joint) in position.
//       Stamped t_{k+1}: the cable's estimate for frame k+1, available without waiting.
#pragma once
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <tandem/cable/cable_params.hpp>
#include <tandem/cable/cable_state.hpp>
#include <tandem/common/hook_spring.hpp>
#include <tandem/common/wind_field.hpp>
#include <vector>

namespace tandem::cable {

using tandem::physics::PointState;
using tandem::physics::WindField;

/// The joints' states, joint i = the "a" end of cable i (W).
using JointStates = std::array<PointState, kCableCount>;

/// The force the cable exerts on a joint, stamped with the instant it is evaluated at.
struct JointForce {
  int64_t t_ns = 0;
  Eigen::Vector3d f_world_n = Eigen::Vector3d::Zero();  // [N] on the joint, W
  double norm_n = 0.0;                                  // [N] |f_world_n| (f_i of the controller)
};

/// What one step reports (see the convention above).
struct StepOutputs {
  int64_t t_ns = 0;                                  // t_{k+1}: the instant of the new state
  std::array<PointState, kCableCount> hook;          // node 1 of each cable at t_{k+1}
  std::array<JointForce, kCableCount> joint_force_at_start;  // at t_k (exchanged joint state)
  std::array<JointForce, kCableCount> joint_force_at_end;    // at t_{k+1} (extrapolated joint)
  PointState payload;                                // payload at t_{k+1}
  bool payload_on_ground = false;                    // payload below the ground plane at t_{k+1}
};

/// Force on the joint from its hook spring (the convention above), the shared law of
/// hook_spring.hpp. Both sides of the coupling call exactly this.
using tandem::physics::hook_force_on_joint;

class CableModel {
 public:
  /// Validates the parameters (throws std::invalid_argument naming the field and `source`).
  explicit CableModel(const CableParams& prm, const std::string& source = "CableParams");

  const CableParams& params() const { return prm_; }
  const DerivedConstants& derived() const { return derived_; }
  const tandem::physics::SpringDamperParams& spring() const { return spring_; }
  int masses_per_cable() const { return prm_.masses_per_cable; }
  int mass_count() const { return derived_.mass_count; }
  /// [kg] mass i in CableState order.
  double mass_kg(int i) const { return i == 2 * prm_.masses_per_cable ? prm_.payload_mass_kg : prm_.link_mass_kg; }

  /// The derivative: accelerations a (3 per mass, CableState order) for positions p and
  /// velocities v (the two halves of CableState::flat), the joints' states at the same
  /// instant, and the wind at t_ns. If force_on_joints is given it receives F_i at that
  /// instant. Reusable by a monolithic integrator (e.g. a test reference).
  void accelerations(const double* p_world_m, const double* v_world_m_s, const JointStates& joints,
                     const WindField& wind, int64_t t_ns, double* a_world_m_s2,
                     std::array<Eigen::Vector3d, kCableCount>* force_on_joints = nullptr) const;

  /// One classic RK4 step from t_ns to t_ns + dt_ns (dt_ns > 0 and even, so the mid-stage
  /// time is an integer nanosecond). joints_at_t: the exchanged joint states at t_ns.
  /// Throws std::invalid_argument on a bad argument (non-finite joint, wrong state size) and
  /// std::runtime_error if the new state is not finite.
  StepOutputs step(CableState& state, const JointStates& joints_at_t, const WindField& wind, int64_t t_ns,
                   int64_t dt_ns);
  /// The same step for sequential (Gauss-Seidel) coupling, where the vehicles have already
  /// stepped: the joints are known at both ends of the step, so stage 4 uses joints_at_t_next
  /// and the mid stages their cubic Hermite midpoint instead of an extrapolation.
  /// joint_force_at_end is then the force the vehicle will see at the start of step k+1.
  StepOutputs step_sequential(CableState& state, const JointStates& joints_at_t, const JointStates& joints_at_t_next,
                              const WindField& wind, int64_t t_ns, int64_t dt_ns);

  /// F_i with the chain state and joint state of the same instant t_ns (the convention above).
  JointForce joint_force(const CableState& state, int cable, const PointState& joint, int64_t t_ns) const;
  /// Payload below the ground plane (ground contact forces active).
  bool payload_on_ground(const CableState& state) const;

  /// [J] kinetic + gravitational (z relative to the ground plane) + spring (hook springs to
  /// the given joints included) + ground-repulsion energy. Diagnostic for energy tests.
  double mechanical_energy_j(const CableState& state, const JointStates& joints) const;

 private:
  void check_state(const CableState& state, const char* who) const;
  void check_step(const CableState& state, int64_t dt_ns) const;
  /// Classic RK4 with the joints given at the stage times t, t + dt/2 (stages 2 and 3), t + dt.
  StepOutputs rk4(CableState& state, const JointStates& joints_at_t, const JointStates& joints_half,
                  const JointStates& joints_end, const WindField& wind, int64_t t_ns, int64_t dt_ns);

  /// Work arrays of one derivative evaluation in structure-of-arrays layout.
  struct Scratch {
    std::vector<double> f;        // the springs' forces on their "a" ends, per cable [x(N+1), y, z]
    std::vector<double> shelter;  // the wind multiplier at each mass (sheltered fields only)
    void size_for(int masses_per_cable, int mass_count);
  };
  /// The derivative on structure-of-arrays state: p and v are [x(n), y(n), z(n)] (n masses,
  /// CableState order), a receives the accelerations in the same layout. Every element goes
  /// through the operations of the force laws in the order stated in accelerations(), so the
  /// result is the same, bit for bit, as evaluating them mass by mass.
  void accelerations_soa(const double* p, const double* v, const JointStates& joints, const WindField& wind,
                         int64_t t_ns, double* a, Scratch& scratch,
                         std::array<Eigen::Vector3d, kCableCount>* force_on_joints) const;

  CableParams prm_;
  DerivedConstants derived_;
  tandem::physics::SpringDamperParams spring_;
  // Per-mass constants (CableState order): the link's or the payload's.
  std::vector<double> mass_kg_, weight_n_, air_friction_, drag_factor_, ground_repulsion_, ground_friction_,
      ground_absorption_;
  // RK4 scratch, structure of arrays [p x, y, z, v x, y, z] of n masses each (sized once;
  // step() therefore is not const and not re-entrant): the state at t_k, the three stage
  // states (whose velocities are the position derivatives k2..k4), the accelerations k1..k4
  // (the velocity derivatives) and the state at t_{k+1}.
  std::vector<double> y0_, s1_, s2_, s3_, a1_, a2_, a3_, a4_, y1_;
  Scratch scratch_;
};

/// Node positions for viewing, one polyline per cable: joint, node 1 .. node N, payload (W).
std::array<std::vector<Eigen::Vector3d>, kCableCount> viewing_polylines(const CableState& state,
                                                                        const JointStates& joints);

}  // namespace tandem::cable
