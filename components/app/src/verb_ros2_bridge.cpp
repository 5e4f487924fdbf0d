// `tandem ros2-bridge`: the ROS 2 bridge standalone, beside any run on a domain (no roster, no
// lock-step gate: what arrives is forwarded). Republishes the chosen tandem topics as ROS 2
// topics (rt/tandem/..., tandem_msgs types; tandem/ros2_bridge/bridge.hpp), and with
// --obstacle-input writes each tandem_msgs ObstacleTrackSet from ROS 2
// (rt/tandem/external/obstacle_tracks) on tandem/obstacle_tracks, as `tandem inject --sets` would
// (an async run's controller judges the tracks). SIGINT and SIGTERM stop it, as does --duration-s.
#include <signal.h>

#include <chrono>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "deployment.hpp"
#include "tandem/ros2_bridge/bridge.hpp"
#include "tandem/transport/qos_loader.hpp"
#include "tandem/transport/vendor.hpp"
#include "verb.hpp"

namespace tandem::app {

namespace {

volatile sig_atomic_t g_bridge_stop = 0;
void on_bridge_signal(int sig) { g_bridge_stop = sig; }

struct BridgeArgs {
  std::optional<std::string> dds;
  uint32_t domain = 0;
  std::string mode = "async";
  std::vector<std::string> topics;
  std::string qos = "ros2";
  bool obstacle_input = false;
  std::optional<double> duration_s;
};

int bridge(const BridgeArgs& a) {
  const transport::Vendor vendor = resolve_vendor("default", a.dds, "tandem ros2-bridge --dds");
  const transport::RunMode mode = *transport::parse_run_mode(a.mode);
  nlohmann::json settings = {{"qos", a.qos}, {"inputs", nlohmann::json::array()}};
  if (!a.topics.empty()) settings["topics"] = a.topics;
  if (a.obstacle_input) settings["inputs"].push_back("obstacle_tracks");
  const ros2_bridge::BridgeConfig cfg = ros2_bridge::parse_settings(settings, "tandem ros2-bridge", mode);

  transport::ParticipantOptions po;
  po.vendor = vendor;
  po.domain_id = a.domain;
  po.name = "tandem-ros2-bridge";
  auto participant = transport::make_participant(po);
  const transport::TopicTable& table = transport::default_topic_table();
  const transport::QosProfiles& profiles = transport::default_qos_profiles();
  ros2_bridge::Bridge b(cfg, table, profiles,
                        [&](const transport::TopicSpec& s, const transport::TypeOps& ops, const transport::QosProfile& q) {
                          return participant->create_writer_erased(s, ops, q);
                        });
  std::vector<std::unique_ptr<transport::ErasedReader>> readers;
  for (const auto& r : b.routes()) {
    transport::QosProfile q = transport::recording_reader_qos(table.qos(r.info->name, mode, profiles), 1000);
    q.partitions = r.info->reader_partitions();
    readers.push_back(participant->create_reader_erased(r.info->spec(), r.ops, q));
  }
  std::unique_ptr<transport::ErasedReader> inbound;
  transport::Writer<msg::ObstacleTrackSet> inbound_out;
  if (cfg.obstacle_input) {
    inbound = participant->create_reader_erased(ros2_bridge::Bridge::inbound_spec(),
                                                transport::TypeOps::of<msg::ObstacleTrackSet>(),
                                                ros2_bridge::ros2_default_qos());
    inbound_out = participant->create_writer<msg::ObstacleTrackSet>(
        ros2_bridge::Bridge::inbound_tandem_topic(), table.qos(ros2_bridge::Bridge::inbound_tandem_topic(), mode, profiles));
  }
  struct sigaction sa {};
  sa.sa_handler = on_bridge_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::cerr << "ros2-bridge: " << transport::to_string(vendor) << " domain " << a.domain << ", " << readers.size()
            << " tandem topics to ROS 2" << (inbound ? ", obstacle tracks from ROS 2" : "") << " (SIGINT/SIGTERM to stop)\n";
  const auto until = a.duration_s ? std::chrono::steady_clock::now() +
                                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                            std::chrono::duration<double>(*a.duration_s))
                                  : std::chrono::steady_clock::time_point::max();
  uint64_t sets_in = 0;
  while (!g_bridge_stop && std::chrono::steady_clock::now() < until) {
    const uint64_t gen = participant->notifier().generation();
    for (std::size_t i = 0; i < readers.size(); ++i)
      readers[i]->take_raw([&](const transport::RawSample& raw) { b.on_sample(i, raw); }, SIZE_MAX);
    if (inbound)
      inbound->take(
          [&](const void* p) {
            inbound_out.write(*static_cast<const msg::ObstacleTrackSet*>(p));
            ++sets_in;
          },
          SIZE_MAX);
    participant->notifier().wait_for(gen, std::chrono::milliseconds(50));
  }
  std::cerr << "ros2-bridge: " << b.counts().forwarded << " samples to " << b.counts().per_ros2_topic.size()
            << " ROS 2 topics";
  if (inbound) std::cerr << ", " << sets_in << " obstacle track sets from ROS 2";
  std::cerr << "\n";
  return 0;
}

}  // namespace

Verb add_ros2_bridge_verb(CLI::App& app) {
  auto a = std::make_shared<BridgeArgs>();
  auto* cmd = app.add_subcommand("ros2-bridge", "show a domain's tandem topics to ROS 2 (rt/tandem/..., tandem_msgs types; "
                                                "docs/ros2.md), optionally taking obstacle tracks from it");
  cmd->add_option("--dds", a->dds, "fastdds or cyclonedds (default: $TANDEM_DDS, else cyclonedds)")
      ->check(CLI::IsMember({"fastdds", "cyclonedds"}));
  cmd->add_option("--domain", a->domain, "DDS domain id (the run's and the ROS 2 graph's: ROS_DOMAIN_ID)")->check(CLI::Range(0, 232));
  cmd->add_option("--mode", a->mode, "the run's mode (picks the QoS profiles of its topics)")->check(CLI::IsMember({"lockstep", "async"}));
  cmd->add_option("--topics", a->topics, "bridge only these tandem topics (default: docs/ros2.md's)")->delimiter(',');
  cmd->add_option("--qos", a->qos, "ros2: ROS 2's default QoS (reliable, volatile, keep last 10); topic: the topic's profile")
      ->check(CLI::IsMember({"ros2", "topic"}));
  cmd->add_flag("--obstacle-input", a->obstacle_input,
                "write ObstacleTrackSets from ROS 2 (rt/tandem/external/obstacle_tracks) on tandem/obstacle_tracks");
  cmd->add_option("--duration-s", a->duration_s, "stop after this many wall-clock seconds")->check(CLI::PositiveNumber);
  return {cmd, [a] {
            try {
              return bridge(*a);
            } catch (const std::exception& e) {
              std::cerr << "ros2-bridge: error: " << e.what() << "\n";
              return 1;
            }
          }};
}

}  // namespace tandem::app
