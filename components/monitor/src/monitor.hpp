// monitor component: watches a run and writes its outputs.
//
// Consumes, at the controller ticks + 1 (iterations floor(j * 1000 / csv_rate_hz) + 1):
//   tandem/vehicle_state key 1, 2; tandem/payload_state; tandem/load_force key 1, 2;
//   tandem/formation_telemetry; tandem/reference; tandem/obstacle_tracks of every source;
//   tandem/velocity_command key 1, 2 and tandem/cable_shape (the latest frame at or
//   before the sample) for the flight-fidelity figures (fidelity.hpp).
// Produces: no topics. Files in the run directory: timeseries.csv (one row per sample) and,
//   after the run, summary.json with figures measured from the run.
// As a roster member it is flow-controlled like everyone else, so it never misses a frame.
#pragma once
#include <algorithm>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "fidelity.hpp"
#include "tandem/runtime/component.hpp"
#include "tandem/scenario/shell_params.hpp"
#include "tandem/runtime/run_result.hpp"
#include "tandem/shells/track_inputs.hpp"

namespace tandem::shells {

/// The range of a signal over the samples it was given; JSON null when it was given none.
struct SignalRange {
  double min = 0, max = 0;
  uint64_t n = 0;
  void add(double x) {
    min = n ? std::min(min, x) : x;
    max = n ? std::max(max, x) : x;
    ++n;
  }
  nlohmann::json to_json() const { return n ? nlohmann::json{{"min", min}, {"max", max}} : nlohmann::json(nullptr); }
};

/// Obstacle detections of a run: activations of task 1 separated by less than `gap_s` form one
/// detection, so a formation grazing the activation radius reports one detection, not dozens.
class DetectionLog {
 public:
  struct Detection {
    double t_s = 0;              // first active sample
    double t_last_active_s = 0;  // last active sample
    double active_s = 0;         // active samples times the sample period
    double distance_m = 0;       // formation centre to the nearest track at t_s
    uint32_t source_id = 0, track_id = 0;
  };
  DetectionLog(double gap_s, double sample_period_s) : gap_s_(gap_s), period_s_(sample_period_s) {}
  /// One sample, in time order; the track is the one nearest the formation centre now.
  void observe(double t_s, bool active, double distance_m, uint32_t source_id, uint32_t track_id);
  const std::vector<Detection>& detections() const { return detections_; }
  nlohmann::json to_json() const;

 private:
  double gap_s_, period_s_;
  std::vector<Detection> detections_;
};

/// The controller's ticks without fresh inputs (async failsafe: it stopped commanding), from its
/// telemetry: consecutive flagged telemetry forms one episode, placed on the monitor's time
/// axis, so a test or a reader can tell which stall made the controller stop. The total adds
/// the increases of the controller's running count (a restarted controller counts from 0).
class InputsMissingLog {
 public:
  struct Episode {
    double t_s = 0;       // first flagged telemetry seen
    double t_last_s = 0;  // last flagged telemetry seen
    uint64_t ticks = 0;   // controller ticks without fresh inputs in the episode
  };
  /// One telemetry sample, in time order: its flag (bit 31) and the controller's running count.
  void observe(double t_s, bool inputs_missing, uint64_t ticks_inputs_missing);
  uint64_t total() const { return total_; }
  const std::vector<Episode>& episodes() const { return episodes_; }
  nlohmann::json to_json() const;

 private:
  std::vector<Episode> episodes_;
  bool open_ = false;
  uint64_t last_count_ = 0, total_ = 0;
};

class Monitor final : public runtime::Component {
 public:
  Monitor(scenario::MonitorShellParams p, const runtime::ComponentContext& ctx);
  void declare_ports(runtime::PortSet& ports) override;
  void initialize(runtime::StepIO& io) override;
  void step(runtime::StepIO& io) override;
  uint64_t digest() const override { return digest_; }

  /// After the run (done or aborted): writes summary.json and returns, when the run is done,
  /// the human summary for the terminal (a dozen lines: the figures a user looks at first and
  /// where the files are).
  runtime::EndReport end_run(const runtime::RunEnd& end) override;
  /// summary.json: the figures measured from the run, the run's outcome (real-time factor,
  /// final digest, exit) and where it was hosted (vendor, deployment).
  nlohmann::json summary(const runtime::RunResult& result) const;

 private:
  /// The summary's block on real deployments (monitor_deployment.cpp): validation of obstacle
  /// tracks by cause, async start-up, stale and missed inputs, members lost and rejoined.
  void add_deployment_summary(nlohmann::json& s, const runtime::RunResult& result) const;
  void observe_fidelity(runtime::StepIO& io, double t, double d, double share, const Eigen::Vector3d& err, double rho,
                        bool task1_active, const msg::VehicleState& v1, const msg::VehicleState& v2,
                        const Eigen::Vector3d& payload, const msg::Reference& ref);
  struct Track {
    double min_distance_m = 1e300;
    double t_min_s = 0;
  };
  struct Phase {
    double t_start_s = 0, t_end_s = 0, rho = 0;
    double share_sum = 0, share_late_sum = 0;
    uint64_t n = 0, n_late = 0;
  };

  scenario::MonitorShellParams scenario_;  // the monitor's blocks of the scenario
  std::string run_dir_;
  runtime::HostInfo host_;  // where the run is hosted, for summary.json
  runtime::Schedule samples_;
  std::ofstream csv_;
  std::string csv_row_;  // the row being written (timeseries.csv)
  runtime::InputHandle<msg::VehicleState> vehicle_[2];
  runtime::InputHandle<msg::LoadForce> force_[2];
  runtime::InputHandle<msg::PayloadState> payload_;
  runtime::InputHandle<msg::FormationTelemetry> telemetry_;
  runtime::InputHandle<msg::Reference> reference_;
  // The same validation as the controller's, for the distances to the tracks it would use.
  TrackInputs tracks_;
  std::vector<controller::ObstacleInput> fused_;
  std::vector<std::pair<uint32_t, uint32_t>> fused_keys_;
  bool async_run_ = false;
  // From the controller's telemetry: validation counts by cause, ticks without fresh inputs.
  static constexpr auto& kTrackRejectCauses = controller::kTrackRejectNames;
  controller::TrackRejectCounts tracks_rejected_{};
  uint32_t last_tracks_used_ = 0;
  InputsMissingLog inputs_missing_;
  runtime::InputHandle<msg::VelocityCommand> command_[2];
  runtime::InputHandle<msg::CableShape> cable_shape_;

  uint64_t n_ = 0, n_settled_ = 0;
  double sq_err_[3] = {0, 0, 0}, sq_err_settled_[3] = {0, 0, 0};
  // d over the run, after 20 s, and after 20 s while task 1 is inactive (controller-notes: d
  // rests in the band and leaves it only while an obstacle is avoided).
  SignalRange d_, d_settled_, d_settled_task1_inactive_;
  std::vector<Phase> phases_;
  std::map<std::pair<uint32_t, uint32_t>, Track> obstacle_distance_;
  DetectionLog detections_;
  FidelityMetrics fidelity_;
  std::vector<msg::VelocityCommand> commands_[2];  // the last few command frames per vehicle
  FidelitySample last_fidelity_;
  bool scenario_buildings_empty_ = true;
  uint64_t digest_ = 0;
};

}  // namespace tandem::shells
