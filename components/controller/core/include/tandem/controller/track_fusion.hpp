// Obstacle tracks from every declared source, validated and fused (middleware-free).
//
// Sources are the scenario's scripted obstacle sources and its external sources (trackers,
// scripts, other teams' applications). Tracks arrive as complete sets of one source (a set
// replaces every set-borne track of that source) or as single updates of one track; both are
// keyed by (source_id, track_id). A sample is validated on arrival and rejected, counted by
// its first failing cause, when it has a NaN or Inf field, lies outside its source's bounds,
// is stamped in the future, is stale (past valid_until_ns or older than the source's maximum
// age) or names a source the scenario does not declare. A rejected sample changes nothing:
// the fused picture is exactly the one without it.
//
// Time: each source has one time base (`now_ns` of accept_* and obstacles_at are in it): the
// run's simulated time for tandem's own sources and in lock-step runs, the wall clock
// (CLOCK_REALTIME) for live external sources in async runs. The caller passes both.
#pragma once
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tandem/controller/formation_controller.hpp"

namespace tandem::controller {

struct TrackObservation {
  uint32_t source_id = 0, track_id = 0;
  Eigen::Vector3d p_world_m = Eigen::Vector3d::Zero();    // at stamp_ns
  Eigen::Vector3d v_world_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d extent_m = Eigen::Vector3d::Zero();     // half sizes
  int64_t stamp_ns = 0, valid_from_ns = 0, valid_until_ns = 0;
  double varsigma = 0.0;
};

struct TrackSourceRule {
  uint32_t source_id = 0;
  bool wall_clock = false;                 // time base: wall clock (live, async) or run time
  std::optional<int64_t> max_age_ns;       // none: only valid_until_ns ages the track
  std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> bounds;  // (min, max), W
};

enum class TrackReject : std::size_t { NonFinite, OutOfBounds, FutureStamp, Stale, UndeclaredSource, kCount };
inline constexpr std::array<const char*, static_cast<std::size_t>(TrackReject::kCount)> kTrackRejectNames = {
    "non_finite", "out_of_bounds", "future_stamp", "stale", "undeclared_source"};
using TrackRejectCounts = std::array<uint64_t, static_cast<std::size_t>(TrackReject::kCount)>;

class TrackFusion {
 public:
  /// `tolerance_ns`: how far a stamp may lie in the future, and a track past its validity,
  /// before it counts (clock skew between processes and hosts; 0 in lock-step).
  TrackFusion(std::vector<TrackSourceRule> sources, int64_t tolerance_ns);

  /// A complete picture of source `set_source_id` (its tracks in any order).
  void accept_set(uint32_t set_source_id, const std::vector<TrackObservation>& tracks, int64_t run_now_ns,
                  int64_t wall_now_ns);
  /// One update of one track.
  void accept_single(const TrackObservation& track, int64_t run_now_ns, int64_t wall_now_ns);
  /// The usable tracks now, ordered by (source_id, track_id), extrapolated to now at their
  /// velocity; expired ones are dropped (not counted: they were good when they arrived).
  /// `keys`, when given, receives each obstacle's (source_id, track_id).
  void obstacles_at(int64_t run_now_ns, int64_t wall_now_ns, std::vector<ObstacleInput>& out,
                    std::vector<std::pair<uint32_t, uint32_t>>* keys = nullptr);

  const TrackRejectCounts& rejected() const { return rejected_; }
  /// Why this sample would be rejected now, or none.
  std::optional<TrackReject> check(uint32_t carrier_source_id, const TrackObservation& t, int64_t now_ns) const;

 private:
  const TrackSourceRule* rule(uint32_t source_id) const;
  int64_t now_for(uint32_t source_id, int64_t run_now_ns, int64_t wall_now_ns) const;
  bool usable(const TrackObservation& t, int64_t now_ns) const;

  std::map<uint32_t, TrackSourceRule> rules_;
  int64_t tolerance_ns_;
  struct Stored {
    TrackObservation track;
    bool from_set = false;
  };
  std::map<std::pair<uint32_t, uint32_t>, Stored> tracks_;
  TrackRejectCounts rejected_{};
};

}  // namespace tandem::controller
