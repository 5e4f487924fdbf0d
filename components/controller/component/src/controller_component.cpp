// controller component: the NSB formation controller (tandem::controller core), ticking at the
// rate of its commands in the topic table (idl/topics.json tandem/velocity_command, 60 Hz).
//
// Consumes, at the ticks k_j = floor(j * 1000 / rate), latency 0: tandem/vehicle_state key 1, 2;
//   tandem/payload_state; tandem/load_force key 1, 2; tandem/reference (frames at the same
//   ticks); and the obstacle tracks of every source the scenario declares (TrackInputs,
//   shells/track_inputs.hpp: in lock-step the latest frame of each source at or before k_j, in
//   async runs every sample from anyone). Every track is validated and fused by (source_id,
//   track_id) (controller/track_fusion.hpp); the obstacles enter sorted by (source_id,
//   track_id), extrapolated to t_{k_j}, and only while valid.
// Produces, tagged k_j + 1: tandem/velocity_command key 1, 2 (valid from k_j + 1 + latency) and
//   tandem/formation_telemetry.
#include <algorithm>
#include <cmath>

#include "tandem/controller/formation_controller.hpp"
#include "tandem/common/digest.hpp"
#include "tandem/runtime/msg_eigen.hpp"
#include "tandem/scenario/shell_params.hpp"
#include "tandem/shells/shells.hpp"
#include "tandem/shells/track_inputs.hpp"

namespace tandem::shells {

namespace {

using runtime::to_eigen;

/// The controller's ticks: the steps of its command stream (published one step later).
runtime::Schedule ticks() { return runtime::table_schedule("tandem/velocity_command"); }

class ControllerComponent final : public runtime::Component {
 public:
  ControllerComponent(const scenario::ControllerShellParams& p, const runtime::ComponentContext& ctx)
      : command_latency_steps_(p.command_latency_steps),
        controller_(p.controller),
        tracks_(p.obstacles, p.external_sources, ctx.mode, ctx.roster),
        ticks_(ticks()) {}

  void declare_ports(runtime::PortSet& ports) override {
    // Frames published during iteration k carry step k + 1: the outputs' schedules are the
    // ticks shifted by one step.
    for (uint32_t id = 1; id <= 2; ++id) {
      vehicle_[id - 1] = ports.input<msg::VehicleState>(
          "tandem/vehicle_state", {.key = id, .frames = runtime::table_schedule("tandem/vehicle_state"), .needed_at = ticks_});
      force_[id - 1] = ports.input<msg::LoadForce>(
          "tandem/load_force", {.key = id, .frames = runtime::table_schedule("tandem/load_force"), .needed_at = ticks_});
      command_out_[id - 1] =
          ports.output<msg::VelocityCommand>("tandem/velocity_command", runtime::table_schedule("tandem/velocity_command", 1));
    }
    payload_ = ports.input<msg::PayloadState>(
        "tandem/payload_state", {.frames = runtime::table_schedule("tandem/payload_state"), .needed_at = ticks_});
    reference_ = ports.input<msg::Reference>("tandem/reference",
                                             {.frames = runtime::table_schedule("tandem/reference"), .needed_at = ticks_});
    tracks_.declare(ports, ticks_);
    telemetry_out_ = ports.output<msg::FormationTelemetry>("tandem/formation_telemetry",
                                                           runtime::table_schedule("tandem/formation_telemetry", 1));
  }

  void initialize(runtime::StepIO&) override { digest_ = state_digest(); }

  void step(runtime::StepIO& io) override {
    tracks_.take_arrivals(io);  // async: every sample since the last iteration, ticks or not
    if (!ticks_.contains(io.k())) return;
    const msg::VehicleState* v1 = io.get(vehicle_[0]);
    const msg::VehicleState* v2 = io.get(vehicle_[1]);
    const msg::PayloadState* pl = io.get(payload_);
    const msg::LoadForce* f1 = io.get(force_[0]);
    const msg::LoadForce* f2 = io.get(force_[1]);
    const msg::Reference* ref = io.get(reference_);
    const uint64_t sample = *ticks_.last_index_at_or_before(static_cast<int64_t>(io.k()));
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
      tracks_.take_frames(io);  // lock-step: each source's frame for this tick
      tracks_.fusion().obstacles_at(io.t_ns(), io.stamp_now_ns(), obstacles_);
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
    for (std::size_t c = 0; c < tm.tracks_rejected.size(); ++c) tm.tracks_rejected[c] = tracks_.fusion().rejected()[c];
    tm.ticks_inputs_missing = ticks_inputs_missing_;
    for (uint32_t id = 1; id <= 2 && commanding; ++id) {
      msg::VelocityCommand c;
      c.vehicle_id = id;
      const int o = static_cast<int>(id - 1) * 4;
      c.v_world_m_s = {v_c[o], v_c[o + 1], v_c[o + 2]};
      c.psi_dot_rad_s = v_c[o + 3];
      c.valid_from_step = io.k() + 1 + command_latency_steps_;
      c.sample = sample;
      io.publish(command_out_[id - 1], c);
    }
    io.publish(telemetry_out_, tm);
    digest_ = state_digest();
  }

  // The state changes only at a tick: the digest is taken there, not at every 1 ms step.
  uint64_t digest() const override { return digest_; }

 private:
  uint64_t state_digest() const { return common::Digest().doubles(controller_.state_vector()).value(); }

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

  uint32_t command_latency_steps_;
  controller::FormationController controller_;
  uint64_t digest_ = 0;  // of controller_ after the last initialize() or tick
  TrackInputs tracks_;
  runtime::Schedule ticks_;
  std::vector<controller::ObstacleInput> obstacles_;
  uint64_t ticks_inputs_missing_ = 0;
  runtime::InputHandle<msg::VehicleState> vehicle_[2];
  runtime::InputHandle<msg::LoadForce> force_[2];
  runtime::InputHandle<msg::PayloadState> payload_;
  runtime::InputHandle<msg::Reference> reference_;
  runtime::OutputHandle<msg::VelocityCommand> command_out_[2];
  runtime::OutputHandle<msg::FormationTelemetry> telemetry_out_;
};

}  // namespace

void register_controller_component(runtime::ComponentRegistry& reg) {
  reg.add("controller", [](const runtime::ComponentContext& ctx) {
    return std::make_unique<ControllerComponent>(scenario::controller_shell_params(ctx.scenario), ctx);
  });
}

}  // namespace tandem::shells
