// The adaptation stage of helicopter-model.md Section 8 ([PAY] Section 5.3): world-frame
// velocity commands [x_dot, y_dot, z_dot, psi_dot] -> the five servo commands, at 500 Hz.
//   1. rotation of command and measured velocity into the heading frame (8.2);
//   2. cascaded PI velocity -> attitude (P with yaw-rate kinematic feed-forward) -> PI rates;
//      PI climb rate -> collective; PI + feed-forward governor -> throttle (8.3); the horizontal
//      velocity integral is held in W and enters through its heading-frame components
//      (project choice, core README: the disturbances are fixed in W while the vehicle yaws);
//   3. saturations, conditional-integration anti-windup, integral clamps (8.5);
//   4. an optional feed-forward of the measured load force (project addition, README): the
//      filtered cable force, -F / m, added to the horizontal acceleration command and to the
//      collective law's vertical acceleration;
//   5. a landed mode (project addition): weight on skids and z_dot command <= the take-off
//      threshold -> flat collective, zero cyclic, heading-rate loops and integrators held, the
//      governor still running; so a vehicle parked with a zero command stays parked, and a
//      climb command lifts it off from the feed-forwards.
// Starting gains of Section 8.4 live in params/adaptation_gains.json.
//
// Consumes per update: VelocityCommand (W, z up, psi_dot CCW positive) and the plant's
// world-frame Outputs (measured states, no estimator). Produces: ServoInputs, held by the
// shell for the next two 1 ms plant steps (zero-order hold). The shell calls update() on the
// steps for which runs_on_step(k) is true (k even), from integer step counters only.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "tandem/helicopter/authority.hpp"
#include "tandem/helicopter/model.hpp"
#include "tandem/helicopter/trim.hpp"

namespace tandem::helicopter {

struct AdaptationGains {
  double controller_period_s = 0.002;
  double Kv_1_s = 0, Kvi_1_s2 = 0, a_max_m_s2 = 0, att_max_rad = 0;
  // Authority bound (project choice, docs/strong-wind.md). Off: Section 8.3 as printed, the sum
  // of the PI and every feed-forward clamped to +/- a_max and the attitude to +/- att_max. On:
  // a_max and att_max clamp the velocity PI's own output (the feedback keeps the spec's
  // aggressiveness), and the total with the feed-forwards (measured load, disturbance
  // observer, command rate) is clamped per axis to the horizontal acceleration the rotor can
  // give with (1 - thrust_reserve) of its maximum thrust while carrying the vehicle and the
  // load's measured pull, and the attitude to that thrust's tilt (authority.hpp). Why: the
  // spec's 4 m/s^2 and 25 deg are starting gains for hover to ~10 m/s; holding station in a
  // 40-50 km/h wind with the cable's drag needs 4.5-6.2 m/s^2 and 24-31 deg on the upwind
  // vehicle (the trim table of docs/strong-wind.md), which the X-Cell can give (trim feasible,
  // below 2000 W up to about 52 km/h) but the clamps did not allow.
  bool authority_bound = false;
  double thrust_reserve = 0.15;
  double Kz_1_s = 0, Kzi_1_s2 = 0, Z_col_m_s2_rad = 0, cos_floor = 0.5;
  double Kphi_1_s = 0, Ktheta_1_s = 0, rate_max_rad_s = 0, r_max_rad_s = 0;
  double Kpp = 0, Kip = 0, Kpq = 0, Kiq = 0, Kpr = 0, Kir = 0, k_cr = 0;
  double Omega_c_rad_s = 0, Kgp_s_rad = 0, Kgi_1_rad = 0, k_ct_1_rad = 0;
  // Landed mode (project addition, README): on the skids with a commanded climb rate at or
  // below the threshold the stage holds flat collective and zero cyclic.
  double takeoff_climb_rate_m_s = 0.05, d_col_landed_rad = 0.0;
  // Load-force feed-forward (project addition, README): the measured force of the cable on the
  // vehicle (Outputs::load_force_world_n), low-pass filtered with time constant `tau` (0: no
  // filter), scaled by `gain` and divided by the vehicle mass, enters the horizontal loop as an
  // acceleration (-F_xy / m, before the a_max clamp) and the collective law as a vertical
  // acceleration (-F_z / m).
  bool load_ff_enabled = false;
  double load_ff_gain = 1.0, load_ff_filter_time_constant_s = 0.0;
  // With the load feed-forward on: the horizontal acceleration is turned into an attitude with
  // the vertical specific force the rotor actually carries, g - gain F_z / m (the load's weight
  // included), instead of g (project addition, README "Flight fidelity").
  bool load_ff_tilt_uses_load = false;
  // With the load feed-forward on: the attitude command is shifted by the flapping that balances
  // the load's moment about the CG (the joint is l_joint below it), so that the rotor disc, not
  // the fuselage, points where the acceleration needs it (project addition, README "Flight fidelity").
  bool load_ff_flap_correction = false;
  // Command feed-forward (project addition, README "Flight fidelity"): the rate of the world-frame
  // velocity command, a dirty derivative (v_cmd - v_f) / tau of a first-order low-pass v_f of the
  // command (time constant tau), clamped per axis to +/- a_max, added to the horizontal
  // acceleration (before the a_max clamp of the loop) and to the vertical acceleration of the
  // collective law. A velocity loop with P feedback lags a ramp by 1/Kv (1.4 s at Kv = 0.7); the
  // feed-forward removes that lag for the smooth commands of formation flight, and its clamp
  // leaves a step's response to the feedback loop.
  bool cmd_ff_enabled = false;
  double cmd_ff_filter_time_constant_s = 0.1, cmd_ff_a_max_m_s2 = 0.5;
  // Horizontal disturbance observer (project addition, README "Flight fidelity"): the measured horizontal
  // acceleration (filtered derivative of the measured velocity, time constant tau_d) minus what
  // the loop asked for (its clamped acceleration command through a first-order model of the
  // attitude response, time constant tau_m, then the same tau_d filter) minus the measured load's
  // share (F / m, filtered alike) is the acceleration of the forces nobody measures: the wind's
  // drag on the airframe, the tilt of the disc against the fuselage, model errors. It is
  // subtracted from the acceleration command, clamped to +/- a_max per axis. The PI's slow
  // integral stays for what is left.
  bool dob_enabled = false;
  double dob_filter_time_constant_s = 0.5, dob_model_time_constant_s = 0.3, dob_a_max_m_s2 = 2.0;
};
AdaptationGains adaptation_gains_from_json(const nlohmann::json& j, const std::string& source_name);
AdaptationGains load_adaptation_gains(const std::string& path);
std::string default_adaptation_gains_path();

/// Trim feed-forwards (Section 8.4): d_col0, d_lat0, d_lon0 = 0, d_r0 = trim d_r_cmd, d_t0, phi_0.
struct Feedforward {
  double d_col0_rad = 0, d_lat0_rad = 0, d_lon0_rad = 0, d_r0_rad = 0, d_t0 = 0;
  double phi0_rad = 0;  // hover trim roll, FRD (right side down positive)
  double g_m_s2 = 9.7917;
  double rho_kg_m3 = 1.151;  // air density of the environment (the authority bound's thrust)
};
/// From a hover trim (Section 7.2 / 7.3 values) in the environment it was solved in (g, rho);
/// d_lon0 = 0 as the spec prescribes.
Feedforward feedforward_from_trim(const TrimResult& hover_trim, const Environment& env);

/// What the last update() clamped (for analysis: docs/strong-wind.md; not part of the state or
/// of the digest). Accelerations in the heading frame (forward, left), m/s^2; attitudes FRD, rad.
struct AdaptationDiagnostics {
  double a_f_unclamped = 0, a_l_unclamped = 0;  // PI (clamped alone with the authority bound) + feed-forwards
  double a_f = 0, a_l = 0;                      // after the clamp of the sum
  double a_sum_max = 0;                         // that clamp: a_max, or the authority's bound
  double theta_d_unclamped = 0, phi_d_unclamped = 0;
  double att_max_rad = 0;                       // the attitude clamp in force
  bool pi_clamped = false;                      // authority bound on: the PI part hit +/- a_max
  bool acceleration_clamped = false;            // the sum hit a_sum_max
  bool attitude_clamped = false;                // theta_d or phi_d hit att_max
  bool collective_clamped = false, cyclic_clamped = false, throttle_clamped = false;
  bool dob_clamped = false;                     // the disturbance observer's estimate at its clamp
};

/// World-frame command of the 60 Hz kinematic controller.
struct VelocityCommand {
  Eigen::Vector3d v_world_m_s = Eigen::Vector3d::Zero();  // [x_dot, y_dot, z_dot] in W (NWU)
  double psi_dot_rad_s = 0;                               // world yaw rate, CCW from above
};

class AdaptationStage {
 public:
  AdaptationStage(const Params& plant, const AdaptationGains& gains, const Feedforward& ff);

  /// 500 Hz on a 1 kHz plant: update on even steps (integer parity, never a clock).
  static bool runs_on_step(int64_t step) { return step % 2 == 0; }

  /// One controller sample. Returns the saturated servo commands.
  ServoInputs update(const VelocityCommand& cmd, const Outputs& measured);

  /// Governor set-point (default gains.Omega_c_rad_s).
  void set_rotor_speed_setpoint(double Omega_c_rad_s) { Omega_c_rad_s_ = Omega_c_rad_s; }
  double rotor_speed_setpoint() const { return Omega_c_rad_s_; }
  /// Integrators to zero (bumpless start at the feed-forwards, Section 8.5).
  void reset();
  const ServoInputs& last_output() const { return last_; }
  /// Controller state, for digests: [I_x, I_y, I_up, I_p, I_q, I_r, I_Omega, I_Omega_landed,
  /// F_x, F_y, F_z]. I_x, I_y: the horizontal velocity integral, held in W (x, y of NWU), see
  /// update(); F: the low-pass filtered load force of the feed-forward (W, N; zero while the
  /// feed-forward is disabled), then V_x, V_y, V_z: the low-pass filtered velocity command of the
  /// command feed-forward (W, m/s; zero while it is disabled), then the disturbance observer's
  /// v_f (2), u_m (2), w_f (2), d (2) (W; zero while it is disabled).
  std::vector<double> to_vector() const;
  /// The same numbers into out[0 .. kPackedSize) (a digest per step without allocating).
  static constexpr int kPackedSize = 22;
  void pack(double* out) const;
  /// The filtered load force the feed-forward uses (W, N), as of the last update.
  const Eigen::Vector3d& filtered_load_force_world_n() const { return F_lp_; }
  /// The disturbance observer's estimate (W, x and y, m/s^2), as of the last update.
  const Eigen::Vector2d& disturbance_estimate_world_m_s2() const { return dob_d_; }
  /// What the last update clamped (landed mode: all false).
  const AdaptationDiagnostics& diagnostics() const { return diag_; }
  /// True if the last update ran in landed mode.
  bool landed() const { return landed_; }

 private:
  Params plant_;
  AdaptationGains k_;
  Feedforward ff_;
  ThrustAuthority authority_;  // usable thrust of the authority bound (its vertical part per sample)
  double Omega_c_rad_s_;
  void update_observer(const Outputs& y, const Eigen::Vector2d& a_cmd_w, bool hold);
  void integrate_horizontal(double c, double s, double e_f, double e_l, double dt, int sat_f, int sat_l);

  double I_x_ = 0, I_y_ = 0, I_up_ = 0, I_p_ = 0, I_q_ = 0, I_r_ = 0, I_Omega_ = 0, I_Omega_landed_ = 0;
  Eigen::Vector3d F_lp_ = Eigen::Vector3d::Zero();  // filtered load force (feed-forward), W, N
  Eigen::Vector3d v_cmd_lp_ = Eigen::Vector3d::Zero();  // filtered velocity command (command feed-forward), W
  // Disturbance observer states (W, horizontal): filtered velocity, modelled achieved
  // acceleration, the same filtered, and the disturbance estimate of the last sample.
  Eigen::Vector2d dob_v_f_ = Eigen::Vector2d::Zero(), dob_u_m_ = Eigen::Vector2d::Zero(), dob_w_f_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d dob_d_ = Eigen::Vector2d::Zero();
  bool dob_primed_ = false;
  bool v_cmd_lp_primed_ = false;
  ServoInputs last_;
  AdaptationDiagnostics diag_;
  bool landed_ = false;
};

}  // namespace tandem::helicopter
