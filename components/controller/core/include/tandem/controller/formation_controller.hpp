// The null-space-based multi-objective kinematic formation controller (Sections 3 and 4,
// read with controller-notes.md).
//
// Consumes, once per controller sample (60 Hz in Section 6): ControllerInput -- the
// configuration q, its measured rate, the measured payload position and velocity, the raw
// load-force norms f1, f2, the active obstacle list (in the fixed order the caller chose), and
// the payload reference with rho.
// Produces: ControllerOutput -- the velocity command v_c = [x1, y1, z1, psi1, x2, y2, z2,
// psi2]_dot (W, m/s and rad/s) and the telemetry of every task.
//
// Tasks and priorities (Section 4.1):
//   1. obstacle avoidance, V (eq. 6-9):       v1 = J1^+ (-k_V V - A_V)
//   2. [d; gamma1; z_l] at one level (eq. 13): dead band eq. (11), gamma1 rate from the force
//      imbalance (erratum 5), payload altitude
//   3. payload x-y (eq. 16), plus the project's swing damping (ControllerParams::k_swing_1_s)
//   4. gamma2 and the headings (eq. 17, errata 3 and 4), every angle error wrapped; in strong
//      wind (ControllerParams::wind_force_on_n or wind_deflection_on_rad > 0) gamma2* across the estimated wind
//      and psi_i* into it
// Combination: eq. (18) by default, or the strict-priority variant with augmented Jacobians.
//
// State (all of it serialisable for a digest): the sample counter, the two 60-sample force
// windows, the last defined orientation references (held while the reference velocity is
// zero), the running mean of the payload's swing offset (task 3's swing damping), and the
// running mean of the hook forces' resultant with the strong-wind latch (task 4). tick()
// allocates nothing; obstacle flags live in a buffer sized at construction.
// Same inputs in the same order -> bit-identical outputs.
#pragma once
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "tandem/controller/controller_params.hpp"
#include "tandem/controller/reference_trajectory.hpp"
#include "tandem/controller/task_geometry.hpp"
#include "tandem/controller/types.hpp"

namespace tandem::controller {

/// One obstacle as the controller sees it (a point with a velocity, W).
struct ObstacleInput {
  Vector3 p_world_m = Vector3::Zero();
  Vector3 v_world_m_s = Vector3::Zero();
  double varsigma = 0.0;  // [-] this obstacle's threshold; 0 = ControllerParams::varsigma
};

struct ControllerInput {
  Vector8 q = Vector8::Zero();      // [m, rad] configuration, W
  Vector8 q_dot = Vector8::Zero();  // [m/s, rad/s] measured rates: the vehicle velocities (W),
                                    // e.g. VehicleState.v_world_m_s; they give alpha_dot (the
                                    // heading entries 3 and 7 are not used)
  Vector3 payload_p_world_m = Vector3::Zero();    // measured payload position
  Vector3 payload_v_world_m_s = Vector3::Zero();  // measured payload velocity
  double f1_n = 0.0;  // [N] raw |F_1| (load on vehicle 1)
  double f2_n = 0.0;  // [N] raw |F_2|
  std::span<const ObstacleInput> obstacles;  // active list, order fixed by the caller
  ReferenceSample reference;                 // payload reference and rho
};

/// Degeneracy and status flags (ControllerTelemetry::flags). Each keeps the output finite.
enum ControllerFlag : uint32_t {
  kFlagVehiclesCoincident = 1u << 0,    // d < coincident_m: 1->2 direction from the angles
  kFlagDistanceSmall = 1u << 1,         // d < d_small_m (0.5 m)
  kFlagStretchLimit = 1u << 2,          // d > 2 sqrt(l^2 - h_min^2): h held at h_min
  kFlagVerticalStack = 1u << 3,         // |xy separation| < horizontal_min_m: gamma2 ill-defined
  kFlagReferenceHeadingHeld = 1u << 4,  // |v*_xy| < v_ref_min: gamma2* held
  kFlagVehicleHeadingHeld = 1u << 5,    // a vehicle's desired velocity < v_ref_min: psi_i* held
  kFlagSwingUndefined = 1u << 6,        // payload on the vehicle axis: alpha_dot := 0
  kFlagObstacleGradientZero = 1u << 7,  // V >= varsigma but J1 below the pinv tolerance
  kFlagTask2RankDeficient = 1u << 8,    // rank J2 < 3
  kFlagTask3RankDeficient = 1u << 9,    // rank J3 < 2
  kFlagTask4RankDeficient = 1u << 10,   // rank J4 < 3
  kFlagForceWindowFilling = 1u << 11,   // fewer than force_window_samples forces seen yet
  kFlagObstacleActive = 1u << 12,       // at least one obstacle has V_i >= varsigma
  kFlagWindAcross = 1u << 13,           // strong wind: gamma2* across the wind, psi_i* into it
};
inline constexpr int kControllerFlagCount = 14;
/// Name of one flag bit ("vehicles_coincident", ...), or "" for an unknown bit.
const char* controller_flag_name(uint32_t bit);
/// "a|b|c" for a flag mask, "" for 0.
std::string describe_flags(uint32_t flags);

struct ControllerTelemetry {
  uint64_t sample = 0;  // index of this tick (0 for the first)
  // task 1
  double potential_V = 0.0;          // [-] V = sum of active V_i
  double potential_max_Vi = 0.0;     // [-] largest V_i (thresholded)
  uint32_t active_obstacles = 0;     // count of V_i >= varsigma; which: active_obstacle_flags()
  double A_V = 0.0;                  // [1/s] eq. (8)
  // task 2
  double distance_band_error_m = 0.0;  // d - clamp(d, d_min, d_max)
  double d_tilde_m_s = 0.0;            // eq. (11): commanded d rate
  double gamma1_rate_cmd_rad_s = 0.0;  // erratum 5: k1 tanh(k2 (f1/rho - f2/(1 - rho)))
  double altitude_error_m = 0.0;       // z_l - z*
  // task 3
  std::array<double, 2> xy_error_m{};  // (x_l - x*, y_l - y*)
  // task 4
  double gamma2_error_rad = 0.0;            // wrap(gamma2 - gamma2*)
  std::array<double, 2> psi_error_rad{};    // wrap(psi_i - psi_i*)
  double gamma2_ref_rad = 0.0;              // gamma2* used (held when undefined)
  std::array<double, 2> psi_ref_rad{};      // psi_i* used
  double wind_deflection_rad = 0.0;         // atan2(|R_xy|, R_z), R the hook forces' mean resultant
  double wind_direction_rad = 0.0;          // atan2 of -R_xy: where the wind blows to
  // measured and derived quantities
  std::array<double, 2> f_filtered_n{};  // [N] sliding-window means of f1, f2
  double d_m = 0.0, gamma1_rad = 0.0, gamma2_rad = 0.0, alpha_rad = 0.0, alpha_rate_rad_s = 0.0, h_m = 0.0;
  // task conflicts: C_ij = J_j J_i^+ (the shapes of Section 4.2), Frobenius norms, in the
  // order |C_12|, |C_13|, |C_14|, |C_23|, |C_24|, |C_34|
  std::array<double, 6> conflict_norm{};
  std::array<int, 4> task_rank{};  // numerical rank of J1..J4
  // the task velocities before combination (v_c^(1..4))
  std::array<Vector8, 4> v_task{};
  uint32_t flags = 0;  // ControllerFlag bits
};

struct ControllerOutput {
  Vector8 v_c = Vector8::Zero();  // [m/s, rad/s] commanded q_dot
  ControllerTelemetry telemetry;
};

/// The task Jacobians, task commands and combination of one tick (for tests and analysis).
struct TaskSet {
  Row8 J1 = Row8::Zero();
  Eigen::Matrix<double, 3, 8> J2 = Eigen::Matrix<double, 3, 8>::Zero();
  Eigen::Matrix<double, 2, 8> J3 = Eigen::Matrix<double, 2, 8>::Zero();
  Eigen::Matrix<double, 3, 8> J4 = Eigen::Matrix<double, 3, 8>::Zero();
  double u1 = 0.0;
  Vector3 u2 = Vector3::Zero();
  Vector2 u3 = Vector2::Zero();
  Vector3 u4 = Vector3::Zero();
  Matrix8 N1 = Matrix8::Identity(), N2 = Matrix8::Identity(), N3 = Matrix8::Identity();
  // strict variant: projectors of the augmented Jacobians [J1; J2] and [J1; J2; J3] ([J1; J2; J4]
  // while the across-wind latch holds: task 4 above task 3)
  Matrix8 N12 = Matrix8::Identity(), N123 = Matrix8::Identity();
};

class FormationController {
 public:
  /// Throws ParamError if the parameters do not validate.
  explicit FormationController(const ControllerParams& params);

  /// One controller sample. Throws std::invalid_argument naming the field at fault for a
  /// non-finite input, rho outside (0, 1), a negative force norm, or more obstacles than
  /// params.max_obstacles; the state is then unchanged.
  ControllerOutput tick(const ControllerInput& in);

  /// Same, also returning the task set of this tick.
  ControllerOutput tick(const ControllerInput& in, TaskSet* tasks);

  /// Per-obstacle V_i >= varsigma flags of the last tick, in input order.
  std::span<const uint8_t> active_obstacle_flags() const { return {active_flags_.data(), last_obstacle_count_}; }

  /// Back to the freshly constructed state.
  void reset();

  /// Digest of the internal state: its length, and the values in a fixed layout:
  /// [sample, window count, f1 window (oldest..newest, force_window_samples values, unfilled =
  /// 0), f2 window (same), formation ref held?, gamma2* held, vehicle 1 ref held?, psi1* held,
  /// vehicle 2 ref held?, psi2* held, swing mean held?, swing mean x, y, wind mean held?, wind
  /// mean x, y, z (the hook forces' resultant), across-wind side (0 = off, +1 or -1)].
  std::size_t state_size() const { return 2 + 2 * static_cast<std::size_t>(window_) + 14; }
  /// Writes state_size() doubles; throws std::invalid_argument if `out` is shorter.
  void serialize_state(std::span<double> out) const;
  std::vector<double> state_vector() const;

  const ControllerParams& params() const { return params_; }
  uint64_t samples() const { return sample_; }
  /// Current sliding-window means (0 before the first sample).
  double filtered_f1_n() const { return window_mean(f1_window_); }
  double filtered_f2_n() const { return window_mean(f2_window_); }

 private:
  void validate_input(const ControllerInput& in) const;
  double window_mean(const std::array<double, kMaxForceWindowSamples>& w) const;
  // The steps of tick(), in its order: the force filter, then the four tasks (each fills its
  // rows of the TaskSet and its telemetry), then their combination.
  std::array<double, 2> filter_forces(const ControllerInput& in, uint32_t& flags);
  void obstacle_task(const ControllerInput& in, const PayloadModel& pm, const Vector3& A_l, TaskSet& ts,
                     ControllerTelemetry& tm);
  void heading_task(const ControllerInput& in, const FormationVariables& fv, bool across_wind, TaskSet& ts,
                    ControllerTelemetry& tm, uint32_t& flags);
  Vector8 combine_tasks(TaskSet& ts, ControllerTelemetry& tm, uint32_t& flags) const;
  /// Task 3's swing-damping velocity k_swing (r - r_mean); updates the running mean.
  Vector2 swing_damping(const ControllerInput& in);
  /// Task 4's wind estimate: updates the payload offset's running mean and the across-wind
  /// latch, fills the telemetry's wind fields; true while the formation is held across.
  bool wind_across(const ControllerInput& in, const FormationVariables& fv, ControllerTelemetry& tm);

  ControllerParams params_;
  GeometryLimits limits_;
  PotentialKernel kernel_;
  PotentialThreshold default_threshold_;
  int window_ = 60;

  // state
  uint64_t sample_ = 0;
  int window_count_ = 0;  // samples in the window (<= window_)
  int window_head_ = 0;   // next slot to write
  std::array<double, kMaxForceWindowSamples> f1_window_{};
  std::array<double, kMaxForceWindowSamples> f2_window_{};
  bool gamma2_ref_valid_ = false;
  double gamma2_ref_held_ = 0.0;
  std::array<bool, 2> psi_ref_valid_{false, false};
  std::array<double, 2> psi_ref_held_{0.0, 0.0};
  bool swing_mean_valid_ = false;
  Vector2 swing_mean_m_ = Vector2::Zero();  // running mean of the payload's x-y offset from the midpoint
  bool wind_mean_valid_ = false;
  Vector3 wind_mean_n_ = Vector3::Zero();   // running mean of the hook forces' resultant f1 c1 + f2 c2
  double wind_side_ = 0.0;  // strong-wind latch: 0 = off, +1 / -1 = gamma2* at wind direction +- pi/2

  // per-tick buffer, sized once
  std::vector<uint8_t> active_flags_;
  std::size_t last_obstacle_count_ = 0;
};

}  // namespace tandem::controller
