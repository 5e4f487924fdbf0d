// mission component: the payload reference and the load-share schedule rho of the scenario.
// Another planner can replace it by publishing the same topic.
//
// Consumes: nothing.
// Produces: tandem/reference at its rate in the topic table (idl/topics.json, the controller's
//           tick rate: frames at steps floor(j * 1000 / rate)), with position, velocity,
//           acceleration, jerk and rho.
#include "tandem/controller/reference_trajectory.hpp"
#include "tandem/mission/waypoint_reference.hpp"
#include "tandem/common/digest.hpp"
#include "tandem/runtime/msg_eigen.hpp"
#include "tandem/scenario/shell_params.hpp"
#include "tandem/shells/shells.hpp"

namespace tandem::shells {

namespace {

class MissionComponent final : public runtime::Component {
 public:
  explicit MissionComponent(scenario::MissionShellParams p)
      : config_(std::move(p)), schedule_(runtime::table_schedule("tandem/reference")) {
    const auto& r = config_.reference;
    if (r.kind == "figure_eight") {
      figure_eight_ = controller::FigureEightReference(
          controller::FigureEightParams{r.radius_m, r.period_s, r.z0_m, r.climb_m});
    } else {
      waypoints_.emplace(r.waypoints);
    }
  }

  void declare_ports(runtime::PortSet& ports) override { out_ = ports.output<msg::Reference>("tandem/reference", schedule_); }

  void initialize(runtime::StepIO& io) override { publish_tick(io, 0); }

  void step(runtime::StepIO& io) override {
    if (schedule_.contains(io.k() + 1)) publish_tick(io, io.k() + 1);
  }

  uint64_t digest() const override { return digest_; }

 private:
  void publish_tick(runtime::StepIO& io, runtime::Step step) {
    const double t_s = static_cast<double>(step) * 1e-3;
    msg::Reference m;
    if (waypoints_) {
      const auto p = waypoints_->sample(t_s);
      m.p_m = runtime::to_array(p.p_m);
      m.v_m_s = runtime::to_array(p.v_m_s);
      m.a_m_s2 = runtime::to_array(p.a_m_s2);
      m.j_m_s3 = runtime::to_array(p.j_m_s3);
    } else {
      const auto p = figure_eight_.sample(t_s);
      m.p_m = runtime::to_array(p.p_m);
      m.v_m_s = runtime::to_array(p.v_m_s);
      m.a_m_s2 = runtime::to_array(p.a_m_s2);
      m.j_m_s3 = runtime::to_array(p.j_m_s3);
    }
    m.rho = scenario::rho_at(config_.rho_schedule, t_s);
    io.publish(out_, m);
    digest_ = common::Digest().u64(digest_).u64(step).bytes(m.p_m.data(), 24).f64(m.rho).value();
  }

  scenario::MissionShellParams config_;
  runtime::Schedule schedule_;
  controller::FigureEightReference figure_eight_;
  std::optional<mission::WaypointReference> waypoints_;
  runtime::OutputHandle<msg::Reference> out_;
  uint64_t digest_ = 0;
};

}  // namespace

void register_mission_component(runtime::ComponentRegistry& reg) {
  reg.add("mission", [](const runtime::ComponentContext& ctx) {
    return std::make_unique<MissionComponent>(scenario::mission_shell_params(ctx.scenario));
  });
}

}  // namespace tandem::shells
