// Obstacle track files: what `tandem inject` publishes and the track player plays in lock-step.
//
// One track observation per line, CSV or JSON (a line that starts with '{' is JSON); blank
// lines and lines starting with '#' are skipped, and a CSV header line starting "t_s" is
// checked and skipped.
//   CSV:  t_s,source_id,track_id,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,ex_m,ey_m,ez_m[,stamp_s[,valid_s]]
//   JSON: {"t_s": 1.5, "source_id": 7, "track_id": 1, "p_world_m": [x, y, z],
//          "v_world_m_s": [vx, vy, vz], "extent_m": [ex, ey, ez], "stamp_s": 1.5, "valid_s": 1.0}
//         (v_world_m_s, extent_m, stamp_s and valid_s optional)
// t_s [s]: when the line is sent, from the start of playback (the run's t = 0 in lock-step);
// non-decreasing. Position, velocity and half extent [m, m/s] in the world frame. stamp_s [s]:
// the observation time on the same axis (default t_s); valid_s [s]: the track is valid from
// its stamp for this long (default 1 s). CSV numbers may be nan, inf or -inf: they are sent as
// such, so that a test can play malformed tracks (the controller rejects them).
// A line that cannot be read is an error naming the source, the line number and the field.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <istream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace tandem::obstacles {

struct TrackRow {
  std::size_t line = 0;          // 1-based line number in its source
  int64_t t_ns = 0;              // [ns] send time from the start of playback
  uint32_t source_id = 0, track_id = 0;
  Eigen::Vector3d p_world_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_world_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d extent_m = Eigen::Vector3d::Zero();
  int64_t stamp_ns = 0;          // [ns] observation time, same axis as t_ns
  int64_t valid_ns = 1'000'000'000;  // [ns] valid from stamp_ns for this long
};

class TrackFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads a stream line by line (stdin included: each row is available as soon as its line is).
class TrackReader {
 public:
  TrackReader(std::istream& in, std::string source_name) : in_(in), name_(std::move(source_name)) {}
  /// The next row, or none at the end. Throws TrackFileError naming source, line and field.
  std::optional<TrackRow> next();

 private:
  std::istream& in_;
  std::string name_;
  std::size_t line_ = 0;
  int64_t last_t_ns_ = 0;
};

/// One JSON track on its own (a live client's message, `tandem view --allow-publish`): the JSON
/// form above, with t_s optional (default 0), the same strict checks (unknown keys, ranges) and
/// errors naming `where` and the field. Its times stay on the sender's axis (t_ns, stamp_ns).
TrackRow read_json_track(const std::string& text, const std::string& where);

/// Every row of a file (throws TrackFileError, also when the file cannot be opened).
std::vector<TrackRow> read_track_file(const std::string& path);

/// Rows of a point moving at constant velocity: p(t) = p0 + v t, one row every 1/rate_hz s
/// for t in [0, duration_s].
std::vector<TrackRow> constant_velocity_rows(uint32_t source_id, uint32_t track_id, const Eigen::Vector3d& p0_world_m,
                                             const Eigen::Vector3d& v_world_m_s, const Eigen::Vector3d& extent_m,
                                             double rate_hz, double duration_s, double valid_s);

}  // namespace tandem::obstacles
