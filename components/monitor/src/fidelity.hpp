// Flight-fidelity figures of a run, measured by the monitor from its samples: how
// well the vehicles track the controller's velocity commands, how often d is inside the band,
// how close the load share comes to rho in calm air, how fast the payload recovers after the
// wind stops, and how close any body comes to a building. Pure: plain samples in, JSON out;
// no runtime, no clock. The monitor feeds one FidelitySample per CSV sample, in time order.
//
// Window definitions (all times simulated; the settle times are stated in summary.json too):
// - "after settling": t >= after_s (20 s, the monitor's existing settle time).
// - task-1 episodes: a sample is excluded while task 1 is active and for task1_settle_s (10 s)
//   after its last active sample.
// - wind changes: the start and end instants of the scenario's wind windows inside the run.
//   "wind_steps" = the wind_step_window_s (10 s) after each change.
// - calm: after settling, no wind on any body (vehicles, payload) now and for the last
//   calm_settle_s (10 s), outside task-1 episodes, and at least rho_settle_s (10 s) after the
//   last change of rho.
// - load share per rho phase: calm air as above but, in place of the fixed rho_settle_s, from
//   the phase's settling: its first calm-air sample with |f1/(f1+f2) - rho| <= share_tolerance
//   (0.03). The paper's law moves gamma1 at most k_gamma1_1 rad/s (tanh <= 1), so a rho step
//   that needs a change of gamma1 takes at least |delta gamma1| / k_gamma1_1 (about 25 s for
//   the step to 2/3 with the paper's 0.01 rad/s); a fixed 10 s window averaged that transient.
//   Each phase reports its settling time beside that bound (null when it never settles), and
//   which fraction of the samples after it stays within the tolerance (so a share that enters
//   the band once and drifts away again shows).
// - turns: after settling, |reference turn rate| >= turn_rate_threshold_rad_s, where the turn
//   rate is (v_x a_y - v_y a_x) / (v_x^2 + v_y^2) of the payload reference.
// - wind recovery: the recovery_window_s (30 s) after each wind window's end inside the run.
// An empty window is JSON null, never 0.
#pragma once
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace tandem::shells {

/// An axis-aligned box (a building).
struct Box {
  Eigen::Vector3d min_world_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_world_m = Eigen::Vector3d::Zero();
};

/// Signed distance from p to the box: positive outside (Euclidean distance to the surface),
/// negative inside (minus the distance to the nearest face), 0 on the surface.
double signed_distance_to_box(const Eigen::Vector3d& p_world_m, const Box& box);

struct FidelitySettings {
  double after_s = 20.0;
  double d_min_m = 3.0, d_max_m = 5.0, d_tolerance_m = 0.05;
  double task1_settle_s = 10.0;
  double calm_settle_s = 10.0;
  double rho_settle_s = 10.0;
  double share_tolerance = 0.03;
  double k_gamma1_1_rad_s = 0.0;  // the controller's rate bound of gamma1; 0: bound not reported
  double wind_step_window_s = 10.0;
  double turn_rate_threshold_rad_s = 0.1;
  double recovery_window_s = 30.0;
  std::vector<double> wind_change_times_s;  // starts and ends of wind windows inside the run
  std::vector<double> wind_stop_times_s;    // ends of wind windows inside the run
  std::vector<std::pair<double, double>> rho_phases;  // (t_start_s, rho), t increasing
  double duration_s = 0.0;
  std::vector<Box> buildings;
  // The vehicles are checked as spheres of the main-rotor radius around the CG (the disc is what
  // strikes a wall first); the payload and the cable nodes as points.
  double vehicle_radius_m = 0.0;
};

/// Root-mean-square accumulator over a fixed number of channels; null when empty.
template <int N>
struct RmsAccumulator {
  std::array<double, N> sum_sq{};
  uint64_t n = 0;
  void add(const std::array<double, N>& e) {
    for (int i = 0; i < N; ++i) sum_sq[i] += e[i] * e[i];
    ++n;
  }
  double rms(int i) const { return n ? std::sqrt(sum_sq[i] / static_cast<double>(n)) : 0.0; }
};

struct FidelitySample {
  double t_s = 0;
  double d_m = 0;
  bool task1_active = false;
  Eigen::Vector3d payload_error_m = Eigen::Vector3d::Zero();  // payload minus reference
  bool have_commands = false;
  // [x_dot, y_dot, z_dot, psi_dot] commanded and actual, per vehicle (W, m/s and rad/s).
  std::array<Eigen::Vector4d, 2> v_cmd{Eigen::Vector4d::Zero(), Eigen::Vector4d::Zero()};
  std::array<Eigen::Vector4d, 2> v_actual{Eigen::Vector4d::Zero(), Eigen::Vector4d::Zero()};
  double share_f1 = 0.5;         // f1 / (f1 + f2)
  double rho = 0.5;
  double gamma1_rad = 0.0;        // asin((z2 - z1) / d) of the vehicles' positions
  bool wind_on_any_body = false;  // wind at a vehicle or the payload is non-zero
  Eigen::Vector3d ref_v_m_s = Eigen::Vector3d::Zero(), ref_a_m_s2 = Eigen::Vector3d::Zero();
  // Points checked against the buildings, in this order: vehicle 1, vehicle 2, payload, then the
  // cable nodes (cable 1's nodes_per_cable nodes, then cable 2's; none without a shape frame).
  std::vector<Eigen::Vector3d> bodies;
  uint32_t nodes_per_cable = 0;
};

class FidelityMetrics {
 public:
  explicit FidelityMetrics(FidelitySettings s);
  void observe(const FidelitySample& s);
  nlohmann::json to_json() const;

  // Read-outs for tests and for the JSON.
  /// Fraction of eligible samples with d in [d_min - tol, d_max + tol]; NaN when none.
  double band_fraction() const;
  uint64_t band_samples() const { return band_n_; }
  double min_clearance_m() const { return clearance_m_; }

  enum Window { kAfterSettling = 0, kCalm, kWindSteps, kTurns, kWindowCount };
  static const char* window_name(int w);
  const RmsAccumulator<4>& velocity_rms(int vehicle, int window) const { return vel_[vehicle][window]; }

 private:
  struct SharePhase {
    double t_start_s = 0, t_end_s = 0, rho = 0;
    bool seen = false, settled = false;
    double gamma1_start_rad = 0, gamma1_settled_rad = 0, t_settled_s = 0;
    double sum_share = 0, sum_err_sq = 0;  // over the calm-air samples from the settling on
    uint64_t n = 0, n_within = 0;          // n_within: of those, |share - rho| <= share_tolerance
  };
  struct Recovery {
    double t_stop_s = 0;
    double sum_sq_xy = 0;
    uint64_t n = 0;
  };
  bool in_window_after(const std::vector<double>& times, double t, double width) const;

  FidelitySettings k_;
  double last_task1_s_ = -std::numeric_limits<double>::infinity();
  double last_wind_s_ = -std::numeric_limits<double>::infinity();
  uint64_t band_n_ = 0, band_in_ = 0;
  std::array<std::array<RmsAccumulator<4>, kWindowCount>, 2> vel_{};
  std::vector<SharePhase> share_;
  std::vector<Recovery> recovery_;
  double clearance_m_ = std::numeric_limits<double>::infinity();
  double clearance_t_s_ = 0;
  std::string clearance_body_;
  static std::string body_name(std::size_t index, uint32_t nodes_per_cable);
  uint64_t bodies_inside_samples_ = 0;
  // Minimum clearance per kind of body: vehicles (rotor disc), payload, cable nodes.
  std::array<double, 3> clearance_by_kind_m_{std::numeric_limits<double>::infinity(),
                                             std::numeric_limits<double>::infinity(),
                                             std::numeric_limits<double>::infinity()};
};

}  // namespace tandem::shells
