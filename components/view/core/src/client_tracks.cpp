#include "tandem/view/client_tracks.hpp"

#include "tandem/controller/track_fusion.hpp"
#include "tandem/obstacles/track_file.hpp"

namespace tandem::view {

namespace {

msg::Vec3 vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

/// [ns] How far a stamp may lie in the future, and a track past its validity: the controller's
/// tolerance for live external sources in async runs (shells/track_inputs.cpp).
constexpr int64_t kAsyncToleranceNs = 100'000'000;

}  // namespace

std::string client_channel_refusal(const ClientChannel& c, bool allow_publish) {
  if (c.topic != kClientTrackTopic)
    return "a client may publish " + std::string(kClientTrackTopic) + " only (a viewer never commands a vehicle)";
  if (!allow_publish) return "client publishing is off (start tandem view with --allow-publish)";
  if (c.encoding != "json") return "encoding '" + c.encoding + "': client tracks are JSON (encoding \"json\")";
  return {};
}

ClientTrackResult client_track(const std::string& payload, const std::string& where, uint64_t client,
                               int64_t arrival_real_ns) {
  ClientTrackResult out;
  obstacles::TrackRow row;
  try {
    row = obstacles::read_json_track(payload, where);
  } catch (const obstacles::TrackFileError& e) {
    out.cause = ClientTrackCause::BadMessage;
    out.error = e.what();
    return out;
  }
  msg::ObstacleTrack t;
  t.source_id = row.source_id;
  t.track_id = row.track_id;
  t.p_world_m = vec3(row.p_world_m);
  t.v_world_m_s = vec3(row.v_world_m_s);
  t.extent_m = vec3(row.extent_m);
  t.stamp_ns = arrival_real_ns + (row.stamp_ns - row.t_ns);
  t.valid_from_ns = t.stamp_ns;
  t.valid_until_ns = t.stamp_ns + row.valid_ns;
  t.varsigma = 0.0;
  t.source = "view-client-" + std::to_string(client);

  // The controller's own check, with this track's source as a declared live source.
  controller::TrackObservation o;
  o.source_id = t.source_id;
  o.track_id = t.track_id;
  o.p_world_m = row.p_world_m;
  o.v_world_m_s = row.v_world_m_s;
  o.extent_m = row.extent_m;
  o.stamp_ns = t.stamp_ns;
  o.valid_from_ns = t.valid_from_ns;
  o.valid_until_ns = t.valid_until_ns;
  const controller::TrackFusion rule({{.source_id = t.source_id, .wall_clock = true}}, kAsyncToleranceNs);
  if (const auto why = rule.check(t.source_id, o, arrival_real_ns)) {
    switch (*why) {
      case controller::TrackReject::NonFinite: out.cause = ClientTrackCause::NonFinite; break;
      case controller::TrackReject::FutureStamp: out.cause = ClientTrackCause::FutureStamp; break;
      default: out.cause = ClientTrackCause::Stale; break;  // the rule has no bounds and declares the source
    }
    out.error = where + ": refused: " + controller::kTrackRejectNames[static_cast<std::size_t>(*why)] +
                (out.cause == ClientTrackCause::FutureStamp ? " (stamp_s lies after t_s, the time of sending)"
                 : out.cause == ClientTrackCause::Stale     ? " (stamp_s + valid_s lies before t_s, the time of sending)"
                                                            : "");
    return out;
  }
  out.track = std::move(t);
  return out;
}

void ClientTrackCounts::count(const ClientTrackResult& r) {
  if (r.track)
    ++written;
  else
    ++refused[static_cast<std::size_t>(r.cause)];
}

std::string ClientTrackCounts::text() const {
  uint64_t n = 0;
  std::string by;
  for (std::size_t i = 0; i < refused.size(); ++i) {
    n += refused[i];
    if (refused[i]) by += std::string(by.empty() ? "" : ", ") + kClientTrackCauseNames[i] + " " + std::to_string(refused[i]);
  }
  return std::to_string(written) + " written, " + std::to_string(n) + " refused" + (by.empty() ? "" : " (" + by + ")");
}

}  // namespace tandem::view
