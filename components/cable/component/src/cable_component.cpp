// cable component: the two cables and the payload (tandem::cable core).
//
// Consumes: tandem/vehicle_state key 1 and 2, every step, latency 0 (the joints' states at
//           t_k) and, with lockstep.coupling = gauss_seidel, also latency -1 (their states at
//           t_{k+1}, which the vehicles publish in the same iteration); tandem/wind_field, once
//           at step 0.
// Produces: tandem/hook_state key 1, 2 (node 1 of each cable), tandem/load_force key 1, 2 and
//           tandem/payload_state at every step; tandem/cable_shape at its rate in the topic table
//           (idl/topics.json, 20 Hz): a view for viewers and the monitor, not part of the coupling.
#include <cmath>

#include "tandem/cable/cable_initial_states.hpp"
#include "tandem/cable/cable_model.hpp"
#include "tandem/runtime/msg_eigen.hpp"
#include "tandem/scenario/shell_params.hpp"
#include "tandem/shells/shells.hpp"

namespace tandem::shells {

namespace {

using runtime::to_array;
using runtime::to_eigen;

class CableComponent final : public runtime::Component {
 public:
  explicit CableComponent(scenario::CableShellParams p)
      : params_(std::move(p)), model_(params_.cable), shape_frames_(runtime::table_schedule("tandem/cable_shape")) {}

  void declare_ports(runtime::PortSet& ports) override {
    const runtime::Schedule vehicle_frames = runtime::table_schedule("tandem/vehicle_state");
    for (uint32_t id = 1; id <= 2; ++id) {
      vehicle_[id - 1] = ports.input<msg::VehicleState>("tandem/vehicle_state", {.key = id, .frames = vehicle_frames});
      if (sequential()) {
        vehicle_next_[id - 1] =
            ports.input<msg::VehicleState>("tandem/vehicle_state", {.key = id, .frames = vehicle_frames, .latency_steps = -1});
      }
    }
    wind_in_ = ports.input<msg::WindField>("tandem/wind_field", {.frames = runtime::Schedule::once_at(0)});
    hook_out_ = ports.output<msg::HookState>("tandem/hook_state", runtime::table_schedule("tandem/hook_state"));
    force_out_ = ports.output<msg::LoadForce>("tandem/load_force", runtime::table_schedule("tandem/load_force"));
    payload_out_ = ports.output<msg::PayloadState>("tandem/payload_state", runtime::table_schedule("tandem/payload_state"));
    shape_out_ = ports.output<msg::CableShape>("tandem/cable_shape", shape_frames_);
  }

  void initialize(runtime::StepIO& io) override {
    cable::JointStates joints = initial_joints();
    if (params_.cable_initial == "hanging") {
      state_ = cable::hanging_equilibrium(model_, {joints[0].p_world_m, joints[1].p_world_m});
    } else {
      state_ = cable::resting_on_ground(model_, {joints[0].p_world_m, joints[1].p_world_m},
                                        params_.payload_initial_world_m.head<2>());
    }
    cable::StepOutputs out;
    out.t_ns = 0;
    for (int c = 0; c < 2; ++c) {
      out.hook[c] = state_.point(state_.node_index(c, 1));
      out.joint_force_at_end[c] = model_.joint_force(state_, c, joints[c], 0);
    }
    out.payload = state_.point(state_.payload_index());
    out.payload_on_ground = model_.payload_on_ground(state_);
    publish(io, out, joints);
  }

  void step(runtime::StepIO& io) override {
    const cable::JointStates joints = read_joints(io, vehicle_, last_joints_);
    if (const msg::WindField* w = io.get(wind_in_)) wind_ = wind_from_msg(*w);
    if (sequential()) {
      const cable::JointStates joints_next = read_joints(io, vehicle_next_, last_joints_next_);
      publish(io, model_.step_sequential(state_, joints, joints_next, wind_, io.t_ns(), runtime::kStepNs), joints_next);
    } else {
      publish(io, model_.step(state_, joints, wind_, io.t_ns(), runtime::kStepNs), joints);
    }
  }

  uint64_t digest() const override { return cable::digest(state_); }

 private:
  bool sequential() const { return params_.coupling == "gauss_seidel"; }

  /// The joints from the vehicles' frames; async runs hold the last known state of a missing one.
  static cable::JointStates read_joints(runtime::StepIO& io, const runtime::InputHandle<msg::VehicleState> (&in)[2],
                                        cable::JointStates& last) {
    for (int c = 0; c < 2; ++c) {
      if (const msg::VehicleState* v = io.get(in[c])) last[c] = {to_eigen(v->p_joint_world_m), to_eigen(v->v_joint_world_m_s)};
    }
    return last;
  }

  /// The joints at t = 0: l_joint (the helicopter's) below each level CG.
  cable::JointStates initial_joints() {
    cable::JointStates j;
    for (int c = 0; c < 2; ++c) {
      j[c].p_world_m = params_.vehicles[c].p_world_m - Eigen::Vector3d(0, 0, params_.l_joint_m);
      last_joints_[c] = last_joints_next_[c] = j[c];
    }
    return j;
  }

  void publish(runtime::StepIO& io, const cable::StepOutputs& out, const cable::JointStates& joints) {
    for (uint32_t c = 0; c < 2; ++c) {
      msg::HookState h;
      h.vehicle_id = c + 1;
      h.p_world_m = to_array(out.hook[c].p_world_m);
      h.v_world_m_s = to_array(out.hook[c].v_world_m_s);
      io.publish(hook_out_, h);
      msg::LoadForce f;
      f.vehicle_id = c + 1;
      f.f_world_n = to_array(out.joint_force_at_end[c].f_world_n);
      f.norm_n = out.joint_force_at_end[c].norm_n;
      io.publish(force_out_, f);
    }
    msg::PayloadState p;
    p.p_world_m = to_array(out.payload.p_world_m);
    p.v_world_m_s = to_array(out.payload.v_world_m_s);
    p.on_ground = out.payload_on_ground;
    io.publish(payload_out_, p);
    const runtime::Step frame_step = io.initializing() ? 0 : io.k() + 1;
    if (shape_frames_.contains(frame_step)) {
      msg::CableShape s;
      const auto lines = cable::viewing_polylines(state_, joints);
      s.cable_count = 2;
      s.nodes_per_cable = static_cast<uint32_t>(lines[0].size());
      for (const auto& line : lines)
        for (const auto& pt : line) s.p_world_m.push_back(runtime::to_vec3(pt));
      io.publish(shape_out_, s);
    }
  }

  scenario::CableShellParams params_;
  cable::CableModel model_;
  runtime::Schedule shape_frames_;
  cable::CableState state_;
  physics::WindField wind_;
  cable::JointStates last_joints_, last_joints_next_;
  runtime::InputHandle<msg::VehicleState> vehicle_[2], vehicle_next_[2];
  runtime::InputHandle<msg::WindField> wind_in_;
  runtime::OutputHandle<msg::HookState> hook_out_;
  runtime::OutputHandle<msg::LoadForce> force_out_;
  runtime::OutputHandle<msg::PayloadState> payload_out_;
  runtime::OutputHandle<msg::CableShape> shape_out_;
};

}  // namespace

void register_cable_component(runtime::ComponentRegistry& reg) {
  reg.add("cable", [](const runtime::ComponentContext& ctx) {
    return std::make_unique<CableComponent>(scenario::cable_shell_params(ctx.scenario));
  });
}

}  // namespace tandem::shells
