// An outside obstacle source on tandem's transport API (find_package(tandem), CMakeLists.txt):
// publishes one track of a declared external source on tandem/obstacle_tracks with the QoS the
// topic table names, on either vendor, pinned to loopback like every tandem participant.
//   obstacle_source VENDOR DOMAIN SOURCE_ID SECONDS X Y Z VX VY VZ   (VENDOR: fastdds | cyclonedds)
// Track 1 starts at (X, Y, Z) [m, world] and moves at (VX, VY, VZ) [m/s]; written at 20 Hz for
// SECONDS, each sample valid for 0.5 s.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "tandem/msg/messages.hpp"
#include "tandem/transport/topics.hpp"
#include "tandem/transport/vendor.hpp"
#include "tandem/transport/wall_clock.hpp"

namespace tt = tandem::transport;

int main(int argc, char** argv) {
  const auto vendor = argc == 11 ? tt::parse_vendor(argv[1]) : std::nullopt;
  if (!vendor) return std::fprintf(stderr, "usage: %s fastdds|cyclonedds DOMAIN SOURCE_ID SECONDS X Y Z VX VY VZ\n", argv[0]), 2;
  tt::ParticipantOptions options{.vendor = *vendor, .domain_id = static_cast<uint32_t>(std::atoi(argv[2])),
                                 .name = "obstacle-source"};
  auto participant = tt::make_participant(options);
  tandem::msg::ObstacleTrackSet set{.source_id = static_cast<uint32_t>(std::atoi(argv[3]))};
  // The topic's async QoS from the profiles compiled into tandem::transport, in the partition
  // its writers use (none for this topic; vehicle states are written in "vehicle-<i>").
  const auto& topic = tt::default_topic_table().at("tandem/obstacle_tracks");
  auto qos = tt::default_topic_table().qos(topic.name, tt::RunMode::Async, tt::default_qos_profiles());
  qos.partitions = topic.writer_partitions(set.source_id);
  auto writer = participant->create_writer<tandem::msg::ObstacleTrackSet>(topic.name, qos);
  set.tracks.push_back({.source_id = set.source_id, .track_id = 1,
                        .v_world_m_s = {std::atof(argv[8]), std::atof(argv[9]), std::atof(argv[10])},
                        .source = "obstacle-source"});
  const tandem::msg::Vec3 p0{std::atof(argv[5]), std::atof(argv[6]), std::atof(argv[7])}, v = set.tracks[0].v_world_m_s;
  const int64_t t0_ns = tt::realtime_ns(), end_ns = t0_ns + static_cast<int64_t>(std::atof(argv[4]) * 1e9);
  long written = 0;
  for (int64_t now = t0_ns; now < end_ns; now = tt::realtime_ns(), ++written) {
    auto& track = set.tracks[0];
    const double t_s = static_cast<double>(now - t0_ns) * 1e-9;
    track.p_world_m = {p0.x + v.x * t_s, p0.y + v.y * t_s, p0.z + v.z * t_s};
    track.stamp_ns = track.valid_from_ns = now;
    track.valid_until_ns = now + 500'000'000;
    writer.write(set);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::printf("obstacle-source: %ld sets written on %s domain %u\n", written, tt::to_string(*vendor), options.domain_id);
}
