// kinematic_vehicle component: an ideal vehicle that follows its velocity command exactly
// (q_dot = v_c, the kinematic model of the paper's Section 4.3). A drop-in replacement for a
// helicopter: same ports, so the controller and the cable cannot tell them apart. The cable's
// pull does not move it.
//
// Consumes: tandem/velocity_command key vehicle_id (the controller's ticks + 1, latency
//           lockstep.command_latency_steps).
// Produces: tandem/vehicle_state key vehicle_id every step; the joint hangs l_joint below the
//           CG (the helicopter's parameter, so the cable attaches identically).
#include <cmath>

#include "tandem/common/digest.hpp"
#include "tandem/runtime/msg_eigen.hpp"
#include "tandem/scenario/shell_params.hpp"
#include "tandem/shells/shells.hpp"

namespace tandem::shells {

namespace {

class KinematicVehicleComponent final : public runtime::Component {
 public:
  KinematicVehicleComponent(scenario::KinematicVehicleShellParams p, const runtime::ComponentContext& ctx)
      : config_(std::move(p)), vehicle_id_(ctx.settings.value("vehicle_id", 0u)) {
    if (vehicle_id_ != 1 && vehicle_id_ != 2)
      throw runtime::RunError("component " + ctx.name + ": settings.vehicle_id must be 1 or 2");
  }

  void declare_ports(runtime::PortSet& ports) override {
    // The controller publishes during its tick k_j, so the frames carry steps k_j + 1.
    command_in_ = ports.input<msg::VelocityCommand>("tandem/velocity_command",
                                                    {.key = vehicle_id_,
                                                     .frames = runtime::table_schedule("tandem/velocity_command", 1),
                                                     .latency_steps = config_.command_latency_steps});
    // Written in partition vehicle-<id> only (idl/topics.json partition_by_key): in a secured run
    // this identity may publish vehicle states nowhere else.
    state_out_ = ports.output<msg::VehicleState>("tandem/vehicle_state", runtime::table_schedule("tandem/vehicle_state"),
                                                 vehicle_id_);
  }

  void initialize(runtime::StepIO& io) override {
    p_world_m_ = config_.vehicles[vehicle_id_ - 1].p_world_m;
    psi_rad_ = config_.vehicles[vehicle_id_ - 1].psi_rad;
    publish(io);
  }

  void step(runtime::StepIO& io) override {
    if (const msg::VelocityCommand* c = io.get(command_in_)) {
      v_world_m_s_ = runtime::to_eigen(c->v_world_m_s);
      psi_dot_rad_s_ = c->psi_dot_rad_s;
    } else if (io.mode() == runtime::RunMode::Async) {
      v_world_m_s_.setZero();
      psi_dot_rad_s_ = 0;
    }
    // q_dot = v_c, held over the 1 ms step: exact integration of a constant rate.
    const double dt = 1e-3;
    p_world_m_ += v_world_m_s_ * dt;
    psi_rad_ = std::remainder(psi_rad_ + psi_dot_rad_s_ * dt, 2.0 * M_PI);
    publish(io);
  }

  uint64_t digest() const override {
    return common::Digest().bytes(p_world_m_.data(), 24).f64(psi_rad_).bytes(v_world_m_s_.data(), 24).f64(psi_dot_rad_s_).value();
  }

 private:
  void publish(runtime::StepIO& io) {
    msg::VehicleState m;
    m.vehicle_id = vehicle_id_;
    m.p_world_m = runtime::to_array(p_world_m_);
    m.v_world_m_s = runtime::to_array(v_world_m_s_);
    m.q_world_body = {std::cos(psi_rad_ / 2), 0.0, 0.0, std::sin(psi_rad_ / 2)};
    m.omega_body_rad_s = {0.0, 0.0, psi_dot_rad_s_};
    m.psi_rad = psi_rad_;
    m.p_joint_world_m = runtime::to_array(p_world_m_ - Eigen::Vector3d(0, 0, config_.l_joint_m));
    m.v_joint_world_m_s = runtime::to_array(v_world_m_s_);
    io.publish(state_out_, m);
  }

  scenario::KinematicVehicleShellParams config_;
  uint32_t vehicle_id_;
  Eigen::Vector3d p_world_m_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_world_m_s_ = Eigen::Vector3d::Zero();
  double psi_rad_ = 0, psi_dot_rad_s_ = 0;
  runtime::InputHandle<msg::VelocityCommand> command_in_;
  runtime::OutputHandle<msg::VehicleState> state_out_;
};

}  // namespace

void register_kinematic_vehicle_component(runtime::ComponentRegistry& reg) {
  reg.add("kinematic_vehicle",
          [](const runtime::ComponentContext& ctx) {
            return std::make_unique<KinematicVehicleComponent>(scenario::kinematic_vehicle_shell_params(ctx.scenario), ctx);
          });
}

}  // namespace tandem::shells
