// Client publishing of `tandem view --allow-publish` (middleware-free): which client topics the
// server accepts, and how one clientMessageData becomes an ObstacleTrack for the run.
//
// Consumes: a client's advertise (topic, encoding) and the payload of each clientMessageData on
// an accepted channel, with the wall-clock time (CLOCK_REALTIME) at which it arrived.
// Produces: msg::ObstacleTrack samples for tandem/obstacle_track (the single-update topic that
// outside sources write, as `tandem inject` does), or the reason a message is refused, counted
// by cause.
//
// Only tandem/obstacle_track in JSON may be advertised, and only with --allow-publish; any other
// topic (a velocity command above all: a viewer must never command a vehicle) is refused in
// every mode. A message is one JSON track, the JSON form of the track files
// (obstacles/track_file.hpp): {"source_id": 7, "track_id": 1, "p_world_m": [x, y, z],
// "v_world_m_s": [...], "extent_m": [...], "stamp_s": ..., "t_s": ..., "valid_s": ...}, read by the
// same strict reader (unknown keys, wrong types and ranges are errors naming the field). Its
// times are on the client's axis: the track's stamp is the arrival time + (stamp_s - t_s) (both
// default 0: stamped on arrival), valid for valid_s (default 1 s). A parsed track is then checked
// by the controller's own rule (controller::TrackFusion::check, as a live external source: wall
// clock, the async tolerance) for what the view can know: finite fields, no future stamp, not
// stale. Whether the scenario declares its source and its bounds hold is the run's to check:
// the controller validates every outside track again on arrival and counts its rejects by cause.
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "tandem/msg/messages.hpp"
#include "tandem/view/protocol.hpp"

namespace tandem::view {

/// The one topic a client may publish.
inline constexpr const char* kClientTrackTopic = "tandem/obstacle_track";

/// "" when a client may advertise `c`, else why it is refused.
std::string client_channel_refusal(const ClientChannel& c, bool allow_publish);

/// Why a client message was not written; `BadMessage`: not a track (JSON, a field); the others
/// are controller::TrackReject's causes the view checks.
enum class ClientTrackCause : std::size_t { BadMessage, NonFinite, FutureStamp, Stale, kCount };
inline constexpr std::array<const char*, static_cast<std::size_t>(ClientTrackCause::kCount)> kClientTrackCauseNames = {
    "bad_message", "non_finite", "future_stamp", "stale"};

struct ClientTrackResult {
  std::optional<msg::ObstacleTrack> track;  // set: write it
  ClientTrackCause cause = ClientTrackCause::BadMessage;
  std::string error;  // why not, naming the message and the field
};

/// One clientMessageData payload of client `client` (connection number), arrived at
/// `arrival_real_ns` (CLOCK_REALTIME). `where` names the message in errors.
ClientTrackResult client_track(const std::string& payload, const std::string& where, uint64_t client,
                               int64_t arrival_real_ns);

/// Client messages written and refused, by cause.
struct ClientTrackCounts {
  uint64_t written = 0;
  std::array<uint64_t, static_cast<std::size_t>(ClientTrackCause::kCount)> refused{};
  void count(const ClientTrackResult& r);
  /// "N written, M refused (bad_message 1, stale 2)".
  std::string text() const;
};

}  // namespace tandem::view
