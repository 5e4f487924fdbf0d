// helicopter component: one X-Cell .60 (tandem::helicopter core) with its 500 Hz adaptation
// stage.
//
// Consumes: tandem/hook_state key vehicle_id, every step, latency 0 (Jacobi coupling: node 1 of
//           its cable at t_k, extrapolated inside the core's RK4 stages — never a held force);
//           tandem/velocity_command key vehicle_id, frames at the controller's ticks + 1 (the
//           topic table's rate), latency lockstep.command_latency_steps; tandem/wind_field once
//           at step 0.
// Produces: tandem/vehicle_state key vehicle_id every step.
// The adaptation stage runs on even steps (integer parity of k), as the core specifies.
#include "tandem/helicopter/adaptation.hpp"
#include "tandem/helicopter/model.hpp"
#include "tandem/helicopter/position_hold.hpp"
#include "tandem/helicopter/trim.hpp"
#include "tandem/common/digest.hpp"
#include "tandem/runtime/msg_eigen.hpp"
#include "tandem/scenario/shell_params.hpp"
#include "tandem/shells/shells.hpp"

namespace tandem::shells {

namespace {

using runtime::to_array;
using runtime::to_eigen;

constexpr double kStep_s = 1e-3;  // the plant step (1 kHz)

class HelicopterComponent final : public runtime::Component {
 public:
  HelicopterComponent(scenario::HelicopterShellParams p, const runtime::ComponentContext& ctx)
      : config_(std::move(p)),
        vehicle_id_(ctx.settings.value("vehicle_id", 0u)),
        params_(config_.vehicle),
        env_{config_.air_density_kg_m3, config_.gravity_m_s2, Eigen::Vector3d::Zero()},
        adaptation_(params_, config_.adaptation_gains,
                    helicopter::feedforward_from_trim(helicopter::solve_trim(params_, env_), env_)) {
    if (vehicle_id_ != 1 && vehicle_id_ != 2)
      throw runtime::RunError("component " + ctx.name + ": settings.vehicle_id must be 1 or 2");
    hook_.attached = true;
    hook_.spring = config_.cable_spring;
  }

  void declare_ports(runtime::PortSet& ports) override {
    hook_in_ = ports.input<msg::HookState>("tandem/hook_state",
                                           {.key = vehicle_id_, .frames = runtime::table_schedule("tandem/hook_state")});
    // The controller publishes during its tick k_j, so the frames carry steps k_j + 1.
    command_in_ = ports.input<msg::VelocityCommand>("tandem/velocity_command",
                                                    {.key = vehicle_id_,
                                                     .frames = runtime::table_schedule("tandem/velocity_command", 1),
                                                     .latency_steps = config_.command_latency_steps});
    wind_in_ = ports.input<msg::WindField>("tandem/wind_field", {.frames = runtime::Schedule::once_at(0)});
    // Written in partition vehicle-<id> only (idl/topics.json partition_by_key): in a secured run
    // this identity may publish vehicle states nowhere else.
    state_out_ = ports.output<msg::VehicleState>("tandem/vehicle_state", runtime::table_schedule("tandem/vehicle_state"),
                                                 vehicle_id_);
  }

  void initialize(runtime::StepIO& io) override {
    const scenario::VehicleInit& init = config_.vehicles[vehicle_id_ - 1];
    const helicopter::InitialCondition ic =
        init.start == "hover" ? helicopter::initial_state_hover_trim(params_, env_, init.p_world_m, init.psi_rad)
                              : helicopter::initial_state_on_ground(params_, env_, init.p_world_m.x(), init.p_world_m.y(),
                                                                    init.psi_rad);
    state_ = ic.state;
    servos_ = ic.inputs;
    publish(io);
  }

  void step(runtime::StepIO& io) override {
    if (const msg::HookState* h = io.get(hook_in_)) {
      hook_.node1_world = {to_eigen(h->p_world_m), to_eigen(h->v_world_m_s)};
    }
    const msg::VelocityCommand* c = io.get(command_in_);
    if (c) {
      command_.v_world_m_s = to_eigen(c->v_world_m_s);
      command_.psi_dot_rad_s = c->psi_dot_rad_s;
    }
    if (const msg::WindField* w = io.get(wind_in_)) wind_ = wind_from_msg(*w);
    const helicopter::Outputs measured = helicopter::world_outputs(params_, state_, last_load_world_n_);
    if (io.mode() == runtime::RunMode::Async) {
      // Stale commands (older than the topic's 50 ms deadline, or none): brake to rest and hold
      // position, altitude and heading; fresh ones release the hold. Lock-step always hands the
      // scheduled command, so the hold never runs there.
      command_ = hold_.command(c ? std::optional(command_) : std::nullopt, measured);
    }
    if (helicopter::AdaptationStage::runs_on_step(static_cast<int64_t>(io.k()))) {
      servos_ = adaptation_.update(command_, measured);
    }
    env_.wind_world_m_s = wind_.at(measured.p_world_m, io.t_ns());
    const helicopter::StepResult r = helicopter::step(params_, state_, servos_, env_, hook_, kStep_s);
    state_ = r.state;
    last_load_world_n_ = r.load_force_world_n;
    publish(io);
  }

  /// The bytes of State::to_vector() and then AdaptationStage::to_vector(), packed on the stack.
  uint64_t digest() const override {
    std::array<double, helicopter::State::kPackedSize> state;
    std::array<double, helicopter::AdaptationStage::kPackedSize> adaptation;
    state_.pack(state.data());
    adaptation_.pack(adaptation.data());
    return common::Digest().bytes(state.data(), sizeof state).bytes(adaptation.data(), sizeof adaptation).value();
  }

 private:
  void publish(runtime::StepIO& io) {
    const helicopter::Outputs o = helicopter::world_outputs(params_, state_, last_load_world_n_);
    msg::VehicleState m;
    m.vehicle_id = vehicle_id_;
    m.p_world_m = to_array(o.p_world_m);
    m.v_world_m_s = to_array(o.v_world_m_s);
    m.q_world_body = {o.q_world_body[0], o.q_world_body[1], o.q_world_body[2], o.q_world_body[3]};
    m.omega_body_rad_s = to_array(o.omega_body_rad_s);
    m.psi_rad = o.psi_rad;
    m.p_joint_world_m = to_array(o.joint_p_world_m);
    m.v_joint_world_m_s = to_array(o.joint_v_world_m_s);
    m.rotor_speed_rad_s = o.rotor_speed_rad_s;
    m.servo_cmd = {servos_.d_col_rad, servos_.d_lat_rad, servos_.d_lon_rad, servos_.d_r_cmd_rad, servos_.d_t};
    io.publish(state_out_, m);
  }

  scenario::HelicopterShellParams config_;
  uint32_t vehicle_id_;
  helicopter::Params params_;
  helicopter::Environment env_;
  helicopter::AdaptationStage adaptation_;
  helicopter::HookInput hook_;
  helicopter::State state_;
  helicopter::ServoInputs servos_;
  helicopter::VelocityCommand command_;
  helicopter::PositionHold hold_{kStep_s};  // async failsafe
  physics::WindField wind_;
  Eigen::Vector3d last_load_world_n_ = Eigen::Vector3d::Zero();
  runtime::InputHandle<msg::HookState> hook_in_;
  runtime::InputHandle<msg::VelocityCommand> command_in_;
  runtime::InputHandle<msg::WindField> wind_in_;
  runtime::OutputHandle<msg::VehicleState> state_out_;
};

}  // namespace

void register_helicopter_component(runtime::ComponentRegistry& reg) {
  reg.add("helicopter", [](const runtime::ComponentContext& ctx) {
    return std::make_unique<HelicopterComponent>(scenario::helicopter_shell_params(ctx.scenario), ctx);
  });
}

}  // namespace tandem::shells
