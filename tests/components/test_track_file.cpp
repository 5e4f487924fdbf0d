// Track files (tandem inject, the track player): rows read as written, nan and inf kept, and
// every unreadable line an error naming the line and the field.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "tandem/obstacles/track_file.hpp"

using namespace tandem::obstacles;

namespace {

std::vector<TrackRow> read(const std::string& text) {
  std::istringstream in(text);
  TrackReader r(in, "tracks.csv");
  std::vector<TrackRow> rows;
  while (auto row = r.next()) rows.push_back(*row);
  return rows;
}

std::string error_of(const std::string& text) {
  try {
    read(text);
  } catch (const TrackFileError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(TrackFile, CsvAndJsonLinesReadTheSameRow) {
  const auto rows = read(
      "# a comment\n"
      "t_s,source_id,track_id,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,ex_m,ey_m,ez_m,stamp_s,valid_s\n"
      "0.5,7,1,6,12,4,0,-1.5,0,0.5,0.5,0.5,0.25,2\n"
      "\n"
      R"({"t_s": 0.5, "source_id": 7, "track_id": 1, "p_world_m": [6, 12, 4], "v_world_m_s": [0, -1.5, 0],)"
      R"( "extent_m": [0.5, 0.5, 0.5], "stamp_s": 0.25, "valid_s": 2})" "\n");
  ASSERT_EQ(rows.size(), 2u);
  for (const auto& r : rows) {
    EXPECT_EQ(r.t_ns, 500'000'000);
    EXPECT_EQ(r.source_id, 7u);
    EXPECT_EQ(r.track_id, 1u);
    EXPECT_EQ(r.p_world_m, Eigen::Vector3d(6, 12, 4));
    EXPECT_EQ(r.v_world_m_s, Eigen::Vector3d(0, -1.5, 0));
    EXPECT_EQ(r.stamp_ns, 250'000'000);
    EXPECT_EQ(r.valid_ns, 2'000'000'000);
  }
  EXPECT_EQ(rows[0].line, 3u);
  EXPECT_EQ(rows[1].line, 5u);
}

TEST(TrackFile, NanAndInfAreKeptForTheConsumerToReject) {
  const auto rows = read("1,7,1,nan,0,0,inf,0,0,0,0,-inf\n");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_TRUE(std::isnan(rows[0].p_world_m.x()));
  EXPECT_TRUE(std::isinf(rows[0].v_world_m_s.x()));
  EXPECT_EQ(rows[0].stamp_ns, rows[0].t_ns);  // stamp defaults to t
}

TEST(TrackFile, BadLinesNameTheLineAndTheField) {
  EXPECT_EQ(error_of("0,7,1,6,x,4,0,0,0,0,0,0\n"), "tracks.csv:1: field y_m: 'x' is not a number");
  EXPECT_EQ(error_of("0,7,-1,6,0,4,0,0,0,0,0,0\n"), "tracks.csv:1: field track_id: '-1' is not an unsigned 32-bit integer");
  EXPECT_EQ(error_of("1,7,1,6,0,4,0,0,0,0,0,0\n0.5,7,1,6,0,4,0,0,0,0,0,0\n"),
            "tracks.csv:2: field t_s: goes back in time (0.500000 s after 1.000000 s)");
  EXPECT_EQ(error_of("0,7,1,6,0,4\n"), "tracks.csv:1: 6 fields, expected 12 to 14 (t_s,...)");
  EXPECT_EQ(error_of("t_s,source,track_id\n"), "tracks.csv:1: field 2: header column 'source', expected 'source_id'");
  EXPECT_NE(error_of("{\"t_s\": 0, \"source_id\": 7, \"track_id\": 1}\n").find("tracks.csv:1: $.p_world_m: missing"),
            std::string::npos)
      << error_of("{\"t_s\": 0, \"source_id\": 7, \"track_id\": 1}\n");
  EXPECT_NE(error_of("{\"t_s\": 0, \"source_id\": 7, \"track_id\": 1, \"p_world_m\": [0, 0, 0], \"speed\": 1}\n")
                .find("speed"),
            std::string::npos);
  EXPECT_NE(error_of("{\"t_s\": 0,\n").find("tracks.csv:1: invalid JSON"), std::string::npos);
  // A number beyond double's range is refused by the JSON parser itself (tests/fuzz).
  EXPECT_NE(error_of("{\"t_s\": 1e400, \"source_id\": 7, \"track_id\": 1, \"p_world_m\": [0, 0, 0]}\n")
                .find("tracks.csv:1: invalid JSON"),
            std::string::npos);
}

TEST(TrackFile, ConstantVelocityPattern) {
  const auto rows = constant_velocity_rows(7, 3, {6, 12, 4}, {0, -2, 0}, {0, 0, 0}, 10.0, 1.0, 0.5);
  ASSERT_EQ(rows.size(), 11u);
  EXPECT_EQ(rows.back().t_ns, 1'000'000'000);
  EXPECT_DOUBLE_EQ(rows.back().p_world_m.y(), 10.0);
  EXPECT_EQ(rows.back().valid_ns, 500'000'000);
}
