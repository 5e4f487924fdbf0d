// track_player component: plays an obstacle track file (tandem/obstacles/track_file.hpp) as one
// external source of the scenario, so that a run with outside tracks stays reproducible in
// lock-step: the file's rows go out at the run's steps, never at wall-clock moments.
//
// Settings: source_id (an external source of the scenario), file (set by `tandem inject
// --lockstep FILE`). The instance must be named "tracks-<source_id>": that is how the
// controller and the monitor know, from the roster alone, that the source is played.
// Consumes: nothing.
// Produces: tandem/obstacle_tracks key source_id at the topic table's rate (idl/topics.json,
//           60 Hz; TrackInputs expects a played source at that rate): at step s the
//           set holds every row with t in (t of the previous set, t_s], each row exactly once,
//           as it is in the file (malformed values included: the consumers validate them).
//           Stamps are on the run's time axis in lock-step, on the wall clock in async runs.
#include "tandem/obstacles/track_file.hpp"
#include "tandem/common/digest.hpp"
#include "tandem/runtime/msg_eigen.hpp"
#include "tandem/scenario/shell_params.hpp"
#include "tandem/shells/shells.hpp"

namespace tandem::shells {

namespace {

class TrackPlayer final : public runtime::Component {
 public:
  TrackPlayer(const scenario::ObstacleSourcesParams& s, const runtime::ComponentContext& ctx)
      : schedule_(runtime::table_schedule("tandem/obstacle_tracks")) {
    source_id_ = ctx.settings.value("source_id", 0u);
    const scenario::ExternalSource* src = nullptr;
    for (const auto& x : s.external_sources)
      if (x.source_id == source_id_) src = &x;
    if (!src)
      throw runtime::RunError("component " + ctx.name + ": settings.source_id " + std::to_string(source_id_) +
                              " names no external source of scenario " + s.scenario_name);
    if (ctx.name != "tracks-" + std::to_string(source_id_))
      throw runtime::RunError("component " + ctx.name + ": a track_player of source " + std::to_string(source_id_) +
                              " must be named tracks-" + std::to_string(source_id_));
    name_ = src->name;
    if (!ctx.settings.contains("file") || !ctx.settings["file"].is_string())
      throw runtime::RunError("component " + ctx.name + ": no track file (settings.file, or tandem inject --lockstep FILE)");
    try {
      rows_ = obstacles::read_track_file(ctx.settings["file"].get<std::string>());
    } catch (const obstacles::TrackFileError& e) {
      throw runtime::RunError("component " + ctx.name + ": " + e.what());
    }
  }

  void declare_ports(runtime::PortSet& ports) override {
    out_ = ports.output<msg::ObstacleTrackSet>("tandem/obstacle_tracks", schedule_);
  }
  void initialize(runtime::StepIO& io) override { publish_tick(io, 0); }
  void step(runtime::StepIO& io) override {
    if (schedule_.contains(io.k() + 1)) publish_tick(io, io.k() + 1);
  }
  uint64_t digest() const override { return digest_; }

 private:
  void publish_tick(runtime::StepIO& io, runtime::Step step) {
    const int64_t t_ns = static_cast<int64_t>(step) * runtime::kStepNs;
    // The stamp axis: the run's time in lock-step; async runs judge external sources by the
    // wall clock, so the file's axis is shifted onto it.
    const int64_t offset_ns = io.mode() == runtime::RunMode::Async ? io.stamp_now_ns() - io.t_ns() : 0;
    msg::ObstacleTrackSet set;
    set.source_id = source_id_;
    common::Digest d;
    d.u64(digest_).u64(step);
    for (; next_ < rows_.size() && rows_[next_].t_ns <= t_ns && set.tracks.size() < 2048; ++next_) {
      const obstacles::TrackRow& r = rows_[next_];
      msg::ObstacleTrack t;
      t.source_id = r.source_id;
      t.track_id = r.track_id;
      t.p_world_m = runtime::to_vec3(r.p_world_m);
      t.v_world_m_s = runtime::to_vec3(r.v_world_m_s);
      t.extent_m = runtime::to_vec3(r.extent_m);
      t.stamp_ns = r.stamp_ns + offset_ns;
      t.valid_from_ns = t.stamp_ns;
      t.valid_until_ns = t.stamp_ns + r.valid_ns;
      t.source = name_.substr(0, 32);
      set.tracks.push_back(t);
      d.u64(r.line);
    }
    io.publish(out_, set);
    digest_ = d.value();
  }

  runtime::Schedule schedule_;
  uint32_t source_id_ = 0;
  std::string name_;
  std::vector<obstacles::TrackRow> rows_;
  std::size_t next_ = 0;
  runtime::OutputHandle<msg::ObstacleTrackSet> out_;
  uint64_t digest_ = 0;
};

}  // namespace

void register_track_player_component(runtime::ComponentRegistry& reg) {
  reg.add("track_player", [](const runtime::ComponentContext& ctx) {
    return std::make_unique<TrackPlayer>(scenario::obstacle_sources_params(ctx.scenario), ctx);
  });
}

}  // namespace tandem::shells
