// controller component: the NSB formation controller (tandem::controller core) at 60 Hz.
//
// Consumes, at the ticks k_j = floor(j * 1000 / 60), latency 0: tandem/vehicle_state key 1, 2;
//   tandem/payload_state; tandem/load_force key 1, 2; tandem/reference (60 Hz frames); and
//   tandem/obstacle_tracks of every obstacle source of the scenario (its own rate; the latest
//   frame at or before k_j) and, in lock-step, of every external source a roster member plays
//   (a track_player named "tracks-<id>", 60 Hz sets). Async runs instead read both obstacle
//   topics whole, every sample, from anyone: tandem/obstacle_tracks sets and
//   tandem/obstacle_track single updates, without run id or lock-step headers (external
//   sources cannot know them). Every track is validated and fused by (source_id, track_id)
//   (controller/track_fusion.hpp); the obstacles enter sorted by (source_id, track_id),
//   extrapolated to t_{k_j}, and only while valid.
// Produces, tagged k_j + 1: tandem/velocity_command key 1, 2 (valid from k_j + 1 + latency) and
//   tandem/formation_telemetry.
#include <algorithm>
#include <cmath>

#include "tandem/shells/shells.hpp"
#include "tandem/scenario/scenario.hpp"
#include "tandem/controller/formation_controller.hpp"
#include "tandem/shells/track_inputs.hpp"
#include "tandem/runtime/digest.hpp"
#include "tandem/runtime/msg_eigen.hpp"

namespace tandem::shells {

namespace {

using runtime::to_eigen;

constexpr uint32_t kRateHz = 60;

class ControllerComponent final : public runtime::Component {
 public:
  explicit ControllerComponent(const runtime::ComponentContext& ctx)
      : scenario_(scenario::parse_scenario(ctx.scenario, "effective configuration")),
        controller_(controller::ControllerParams::from_json(ctx.scenario.at("controller"),
                                                            "effective configuration: $.controller")),
        fusion_(make_track_fusion(scenario_, ctx.mode)) {
    for (const auto& src : scenario_.obstacles) source_rates_.emplace_back(src.source_id, src.rate_hz);
    for (uint32_t id : played_external_sources(scenario_, ctx.roster)) source_rates_.emplace_back(id, kTrackPlayerRateHz);
    std::sort(source_rates_.begin(), source_rates_.end());
  }

  void declare_ports(runtime::PortSet& ports) override {
    const runtime::Schedule ticks = runtime::Schedule::at_rate(kRateHz);
    for (uint32_t id = 1; id <= 2; ++id) {
      vehicle_[id - 1] = ports.input<msg::VehicleState>("tandem/vehicle_state", {.key = id, .needed_at = ticks});
      force_[id - 1] = ports.input<msg::LoadForce>("tandem/load_force", {.key = id, .needed_at = ticks});
      command_out_[id - 1] = ports.output<msg::VelocityCommand>("tandem/velocity_command", runtime::Schedule::at_rate(kRateHz, 1));
    }
    payload_ = ports.input<msg::PayloadState>("tandem/payload_state", {.needed_at = ticks});
    reference_ = ports.input<msg::Reference>("tandem/reference", {.frames = ticks, .needed_at = ticks});
    if (ports.mode() == runtime::RunMode::Lockstep) {
      for (const auto& [id, rate] : source_rates_) {
        tracks_.push_back(ports.input<msg::ObstacleTrackSet>(
            "tandem/obstacle_tracks", {.key = id, .frames = runtime::Schedule::at_rate(rate), .needed_at = ticks}));
      }
    } else {
      all_sets_ = ports.input<msg::ObstacleTrackSet>("tandem/obstacle_tracks", {.external = true, .every_sample = true});
      all_singles_ = ports.input<msg::ObstacleTrack>("tandem/obstacle_track", {.external = true, .every_sample = true});
    }
    telemetry_out_ = ports.output<msg::FormationTelemetry>("tandem/formation_telemetry", runtime::Schedule::at_rate(kRateHz, 1));
  }

  void initialize(runtime::StepIO&) override { digest_ = state_digest(); }

  void step(runtime::StepIO& io) override {
    if (io.mode() == runtime::RunMode::Async) {
      // Every sample that arrived since the last iteration, ticks or not.
      ingest_track_sets(fusion_, io.get_all(all_sets_), io.t_ns(), io.stamp_now_ns(), scratch_);
      ingest_single_tracks(fusion_, io.get_all(all_singles_), io.t_ns(), io.stamp_now_ns());
    }
    if (!runtime::Schedule::at_rate(kRateHz).contains(io.k())) return;
    const msg::VehicleState* v1 = io.get(vehicle_[0]);
    const msg::VehicleState* v2 = io.get(vehicle_[1]);
    const msg::PayloadState* pl = io.get(payload_);
    const msg::LoadForce* f1 = io.get(force_[0]);
    const msg::LoadForce* f2 = io.get(force_[1]);
    const msg::Reference* ref = io.get(reference_);
    const uint64_t sample = *runtime::Schedule::at_rate(kRateHz).last_index_at_or_before(static_cast<int64_t>(io.k()));
    controller::Vector8 v_c = controller::Vector8::Zero();
    msg::FormationTelemetry tm;
    const bool commanding = v1 && v2 && pl && f1 && f2 && ref;
    if (commanding) {
      controller::ControllerInput in;
      in.q << v1->p_world_m[0], v1->p_world_m[1], v1->p_world_m[2], v1->psi_rad, v2->p_world_m[0], v2->p_world_m[1],
          v2->p_world_m[2], v2->psi_rad;
      in.q_dot << v1->v_world_m_s[0], v1->v_world_m_s[1], v1->v_world_m_s[2], heading_rate_world_rad_s(*v1), v2->v_world_m_s[0],
          v2->v_world_m_s[1], v2->v_world_m_s[2], heading_rate_world_rad_s(*v2);
      in.payload_p_world_m = to_eigen(pl->p_world_m);
      in.payload_v_world_m_s = to_eigen(pl->v_world_m_s);
      in.f1_n = f1->norm_n;
      in.f2_n = f2->norm_n;
      in.reference.p_m = to_eigen(ref->p_m);
      in.reference.v_m_s = to_eigen(ref->v_m_s);
      in.reference.a_m_s2 = to_eigen(ref->a_m_s2);
      in.reference.j_m_s3 = to_eigen(ref->j_m_s3);
      in.reference.rho = ref->rho;
      if (io.mode() == runtime::RunMode::Lockstep) {
        std::vector<const msg::ObstacleTrackSet*> sets;  // sources in ascending source_id
        for (const auto& h : tracks_)
          if (const auto* set = io.get(h)) sets.push_back(set);
        ingest_track_sets(fusion_, sets, io.t_ns(), io.t_ns(), scratch_);
      }
      fusion_.obstacles_at(io.t_ns(), io.stamp_now_ns(), obstacles_);
      in.obstacles = obstacles_;
      const controller::ControllerOutput out = controller_.tick(in);
      v_c = out.v_c;
      fill_telemetry(out.telemetry, tm);
    } else {
      // Async only (lock-step always hands every input): without a fresh vehicle, payload,
      // force or reference sample the controller stops commanding, and its telemetry says so;
      // the vehicles' own failsafe (stale commands: hold position) takes over.
      tm.flags = kTelemetryFlagInputsMissing;
      ++ticks_inputs_missing_;
    }
    tm.sample = sample;
    tm.tracks_used = static_cast<uint32_t>(obstacles_.size());
    for (std::size_t c = 0; c < tm.tracks_rejected.size(); ++c) tm.tracks_rejected[c] = fusion_.rejected()[c];
    tm.ticks_inputs_missing = ticks_inputs_missing_;
    for (uint32_t id = 1; id <= 2 && commanding; ++id) {
      msg::VelocityCommand c;
      c.vehicle_id = id;
      const int o = static_cast<int>(id - 1) * 4;
      c.v_world_m_s = {v_c[o], v_c[o + 1], v_c[o + 2]};
      c.psi_dot_rad_s = v_c[o + 3];
      c.valid_from_step = io.k() + 1 + scenario_.command_latency_steps;
      c.sample = sample;
      io.publish(command_out_[id - 1], c);
    }
    io.publish(telemetry_out_, tm);
    digest_ = state_digest();
  }

  // The state changes only at a tick: the digest is taken there, not at every 1 ms step.
  uint64_t digest() const override { return digest_; }

 private:
  uint64_t state_digest() const { return runtime::Digest().doubles(controller_.state_vector()).value(); }

  static void fill_telemetry(const controller::ControllerTelemetry& t, msg::FormationTelemetry& m) {
    m.potential_V = t.potential_V;
    m.active_obstacles = t.active_obstacles;
    m.e_distance_m = t.distance_band_error_m;
    m.e_gamma1_rate_rad_s = t.gamma1_rate_cmd_rad_s;
    m.e_altitude_m = t.altitude_error_m;
    m.e_xy_m = t.xy_error_m;
    m.e_gamma2_rad = t.gamma2_error_rad;
    m.e_psi_rad = t.psi_error_rad;
    m.f_filtered_n = t.f_filtered_n;
    m.d_m = t.d_m;
    m.gamma1_rad = t.gamma1_rad;
    m.gamma2_rad = t.gamma2_rad;
    m.alpha_rad = t.alpha_rad;
    m.h_m = t.h_m;
    m.conflict_norm = t.conflict_norm;
    m.flags = t.flags;
  }

  scenario::Scenario scenario_;
  controller::FormationController controller_;
  uint64_t digest_ = 0;  // of controller_ after the last initialize() or tick
  std::vector<std::pair<uint32_t, uint32_t>> source_rates_;  // (source_id, rate_hz), ascending
  controller::TrackFusion fusion_;
  std::vector<controller::ObstacleInput> obstacles_;
  std::vector<controller::TrackObservation> scratch_;
  uint64_t ticks_inputs_missing_ = 0;
  runtime::InputHandle<msg::VehicleState> vehicle_[2];
  runtime::InputHandle<msg::LoadForce> force_[2];
  runtime::InputHandle<msg::PayloadState> payload_;
  runtime::InputHandle<msg::Reference> reference_;
  std::vector<runtime::InputHandle<msg::ObstacleTrackSet>> tracks_;  // lock-step: one per source
  runtime::InputHandle<msg::ObstacleTrackSet> all_sets_;              // async: every set, from anyone
  runtime::InputHandle<msg::ObstacleTrack> all_singles_;              // async: every single update
  runtime::OutputHandle<msg::VelocityCommand> command_out_[2];
  runtime::OutputHandle<msg::FormationTelemetry> telemetry_out_;
};

}  // namespace

void register_controller_component(runtime::ComponentRegistry& reg) {
  reg.add("controller", [](const runtime::ComponentContext& ctx) { return std::make_unique<ControllerComponent>(ctx); });
}

}  // namespace tandem::shells
