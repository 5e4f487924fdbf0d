// An outside reader on tandem's transport API (find_package(tandem), CMakeLists.txt): counts the
// vehicle states of a run for SECONDS and prints each vehicle's last position.
//   state_reader VENDOR DOMAIN SECONDS [default-partition]       (VENDOR: fastdds | cyclonedds)
// tandem/vehicle_state is partitioned by key: vehicle i writes in "vehicle-<i>". The reader reads
// the partitions tandem's own readers read ("" and "vehicle-*"); with `default-partition` it
// reads the default partition only, as a reader that sets no PARTITION does, and sees nothing.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <thread>

#include "tandem/msg/messages.hpp"
#include "tandem/transport/topics.hpp"
#include "tandem/transport/vendor.hpp"

namespace tt = tandem::transport;

int main(int argc, char** argv) {
  const auto vendor = argc == 4 || argc == 5 ? tt::parse_vendor(argv[1]) : std::nullopt;
  if (!vendor) return std::fprintf(stderr, "usage: %s fastdds|cyclonedds DOMAIN SECONDS [default-partition]\n", argv[0]), 2;
  auto participant = tt::make_participant({.vendor = *vendor, .domain_id = static_cast<uint32_t>(std::atoi(argv[2]))});
  const auto& topic = tt::default_topic_table().at("tandem/vehicle_state");
  auto qos = tt::default_topic_table().qos(topic.name, tt::RunMode::Async, tt::default_qos_profiles());
  if (argc == 4) qos.partitions = topic.reader_partitions();
  auto reader = participant->create_reader<tandem::msg::VehicleState>(topic.name, qos);
  std::map<uint32_t, tandem::msg::VehicleState> last;
  long samples = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(std::atof(argv[3]));
  while (std::chrono::steady_clock::now() < end) {
    samples += reader.take_each([&](const tandem::msg::VehicleState& s) { last[s.vehicle_id] = s; });
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::printf("state-reader (%s): %ld samples from %d writers\n", argc == 4 ? "\"\", vehicle-*" : "default partition",
              samples, reader.status().matched_writers);
  for (const auto& [id, s] : last) std::printf("  vehicle %u at (%.2f, %.2f, %.2f) m\n", id, s.p_world_m[0], s.p_world_m[1], s.p_world_m[2]);
}
