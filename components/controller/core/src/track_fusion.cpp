#include "tandem/controller/track_fusion.hpp"

#include <cmath>

namespace tandem::controller {

namespace {
// Stamps and validity times come from the wire (any source may send any int64): sums and
// differences with them saturate instead of overflowing.
int64_t add_sat(int64_t a, int64_t b) {
  int64_t r;
  return __builtin_add_overflow(a, b, &r) ? (b > 0 ? INT64_MAX : INT64_MIN) : r;
}
int64_t sub_sat(int64_t a, int64_t b) {
  int64_t r;
  return __builtin_sub_overflow(a, b, &r) ? (b < 0 ? INT64_MAX : INT64_MIN) : r;
}
}  // namespace

TrackFusion::TrackFusion(std::vector<TrackSourceRule> sources, int64_t tolerance_ns) : tolerance_ns_(tolerance_ns) {
  for (auto& r : sources) rules_[r.source_id] = std::move(r);
}

const TrackSourceRule* TrackFusion::rule(uint32_t source_id) const {
  auto it = rules_.find(source_id);
  return it == rules_.end() ? nullptr : &it->second;
}

int64_t TrackFusion::now_for(uint32_t source_id, int64_t run_now_ns, int64_t wall_now_ns) const {
  const TrackSourceRule* r = rule(source_id);
  return r && r->wall_clock ? wall_now_ns : run_now_ns;
}

std::optional<TrackReject> TrackFusion::check(uint32_t carrier_source_id, const TrackObservation& t,
                                              int64_t now_ns) const {
  const bool finite = t.p_world_m.allFinite() && t.v_world_m_s.allFinite() && t.extent_m.allFinite() &&
                      std::isfinite(t.varsigma);
  if (!finite) return TrackReject::NonFinite;
  // A set carries one source: a track inside it that names another is not that source's.
  const TrackSourceRule* r = rule(t.source_id);
  if (!r || t.source_id != carrier_source_id) return TrackReject::UndeclaredSource;
  if (r->bounds && !((t.p_world_m.array() >= r->bounds->first.array()).all() &&
                     (t.p_world_m.array() <= r->bounds->second.array()).all()))
    return TrackReject::OutOfBounds;
  if (t.stamp_ns > add_sat(now_ns, tolerance_ns_)) return TrackReject::FutureStamp;
  if (!usable(t, now_ns)) return TrackReject::Stale;
  return std::nullopt;
}

bool TrackFusion::usable(const TrackObservation& t, int64_t now_ns) const {
  if (now_ns > add_sat(t.valid_until_ns, tolerance_ns_)) return false;
  const TrackSourceRule* r = rule(t.source_id);
  if (r && r->max_age_ns && sub_sat(now_ns, t.stamp_ns) > add_sat(*r->max_age_ns, tolerance_ns_)) return false;
  return true;
}

void TrackFusion::accept_set(uint32_t set_source_id, const std::vector<TrackObservation>& tracks, int64_t run_now_ns,
                             int64_t wall_now_ns) {
  // An undeclared carrier: every track in it is counted, none replaces anything.
  const int64_t now = now_for(set_source_id, run_now_ns, wall_now_ns);
  std::vector<const TrackObservation*> good;
  for (const auto& t : tracks) {
    if (const auto why = check(set_source_id, t, now)) {
      ++rejected_[static_cast<std::size_t>(*why)];
    } else {
      good.push_back(&t);
    }
  }
  if (!rule(set_source_id)) return;
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    it = it->first.first == set_source_id && it->second.from_set ? tracks_.erase(it) : std::next(it);
  }
  for (const auto* t : good) tracks_[{t->source_id, t->track_id}] = {*t, true};
}

void TrackFusion::accept_single(const TrackObservation& t, int64_t run_now_ns, int64_t wall_now_ns) {
  if (const auto why = check(t.source_id, t, now_for(t.source_id, run_now_ns, wall_now_ns))) {
    ++rejected_[static_cast<std::size_t>(*why)];
    return;
  }
  tracks_[{t.source_id, t.track_id}] = {t, false};
}

void TrackFusion::obstacles_at(int64_t run_now_ns, int64_t wall_now_ns, std::vector<ObstacleInput>& out,
                               std::vector<std::pair<uint32_t, uint32_t>>* keys) {
  out.clear();
  if (keys) keys->clear();
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    const TrackObservation& t = it->second.track;
    const int64_t now = now_for(t.source_id, run_now_ns, wall_now_ns);
    if (!usable(t, now)) {
      it = tracks_.erase(it);
      continue;
    }
    ++it;
    if (now < t.valid_from_ns) continue;  // not yet valid: kept for later
    ObstacleInput o;
    o.v_world_m_s = t.v_world_m_s;
    o.p_world_m = t.p_world_m + t.v_world_m_s * (static_cast<double>(sub_sat(now, t.stamp_ns)) * 1e-9);
    o.varsigma = t.varsigma;
    // Finite fields can still extrapolate beyond double's range (a huge velocity, an old stamp):
    // such an obstacle is nowhere the vehicles can reach, and the controller takes finite ones only.
    if (!o.p_world_m.allFinite()) continue;
    out.push_back(o);
    if (keys) keys->emplace_back(t.source_id, t.track_id);
  }
}

}  // namespace tandem::controller
