// obstacles component: one scripted obstacle source of the scenario (static points, moving
// circles, building walls sub-sampled into fixed points).
//
// Consumes: nothing.
// Produces: tandem/obstacle_tracks key source_id at the source's rate (60 Hz by default): one
//           ObstacleTrackSet per tick, empty sets included, so that "no obstacles" differs
//           from "late". External trackers publish on the same topic with their own source_id.
#include <cmath>

#include "tandem/common/digest.hpp"
#include "tandem/runtime/msg_eigen.hpp"
#include "tandem/scenario/shell_params.hpp"
#include "tandem/shells/shells.hpp"

namespace tandem::shells {

namespace {

class ObstaclesComponent final : public runtime::Component {
 public:
  ObstaclesComponent(const scenario::ObstacleSourcesParams& s, const runtime::ComponentContext& ctx) {
    const uint32_t id = ctx.settings.value("source_id", 0u);
    for (const auto& src : s.obstacles)
      if (src.source_id == id) source_ = src;
    if (source_.source_id == 0 || source_.source_id != id) {
      throw runtime::RunError("component " + ctx.name + ": settings.source_id " + std::to_string(id) +
                              " names no obstacle source of scenario " + s.scenario_name);
    }
    for (const auto& b : source_.buildings)
      for (const auto& p : building_wall_points(b)) walls_.push_back(p);
    schedule_ = runtime::Schedule::at_rate(source_.rate_hz);  // the scenario's, per source
  }

  void declare_ports(runtime::PortSet& ports) override {
    out_ = ports.output<msg::ObstacleTrackSet>("tandem/obstacle_tracks", schedule_);
  }

  void initialize(runtime::StepIO& io) override { publish_tick(io, 0); }

  void step(runtime::StepIO& io) override {
    const runtime::Step next = io.k() + 1;
    if (schedule_.contains(next)) publish_tick(io, next);
  }

  uint64_t digest() const override { return digest_; }

 private:
  void publish_tick(runtime::StepIO& io, runtime::Step step) {
    const int64_t t_ns = static_cast<int64_t>(step) * runtime::kStepNs;
    const double t_s = static_cast<double>(t_ns) * 1e-9;
    // A track stays usable for three periods: a consumer that misses a tick keeps it.
    const int64_t valid_ns = 3 * 1'000'000'000LL / source_.rate_hz;
    msg::ObstacleTrackSet set;
    set.source_id = source_.source_id;
    uint32_t track_id = 0;
    auto add = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& v, const Eigen::Vector3d& extent, double varsigma) {
      msg::ObstacleTrack t;
      t.source_id = source_.source_id;
      t.track_id = ++track_id;
      t.p_world_m = runtime::to_vec3(p);
      t.v_world_m_s = runtime::to_vec3(v);
      t.extent_m = runtime::to_vec3(extent);
      t.stamp_ns = t_ns;
      t.valid_from_ns = t_ns;
      t.valid_until_ns = t_ns + valid_ns;
      t.varsigma = varsigma;
      t.source = source_.name;
      set.tracks.push_back(t);
    };
    for (const auto& sp : source_.static_points) add(sp.p_world_m, Eigen::Vector3d::Zero(), sp.extent_m, sp.varsigma);
    for (const auto& c : source_.circles) {
      const double w = 2.0 * M_PI / c.period_s;
      const double a = w * t_s + c.phase_rad;
      const Eigen::Vector3d p = c.center_world_m + c.radius_m * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
      const Eigen::Vector3d v = c.radius_m * w * Eigen::Vector3d(-std::sin(a), std::cos(a), 0.0);
      add(p, v, Eigen::Vector3d::Zero(), c.varsigma);
    }
    for (const auto& p : walls_) add(p, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0);
    io.publish(out_, set);
    common::Digest d;
    d.u64(digest_).u64(step);
    for (const auto& t : set.tracks) d.f64(t.p_world_m.x).f64(t.p_world_m.y).f64(t.p_world_m.z);
    digest_ = d.value();
  }

  scenario::ObstacleSource source_;
  std::vector<Eigen::Vector3d> walls_;
  runtime::Schedule schedule_;
  runtime::OutputHandle<msg::ObstacleTrackSet> out_;
  uint64_t digest_ = 0;
};

}  // namespace

void register_obstacles_component(runtime::ComponentRegistry& reg) {
  reg.add("obstacles", [](const runtime::ComponentContext& ctx) {
    return std::make_unique<ObstaclesComponent>(scenario::obstacle_sources_params(ctx.scenario), ctx);
  });
}

}  // namespace tandem::shells
