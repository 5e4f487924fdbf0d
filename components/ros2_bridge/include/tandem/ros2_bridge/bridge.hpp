// The ROS 2 bridge's routes: which tandem topics go out to a ROS 2 graph under which names, and
// what comes in. Shared by the component (kind "ros2_bridge") and `tandem ros2-bridge`.
//
// ROS 2 sees a DDS topic only under its conventions (design.ros2.org, "Topic and Service name
// mapping to DDS"): topic rt/<name>, type <package>::msg::dds_::<Type>_, keyless, @final XCDR1.
// tandem's types in those conventions are the generated package tandem_msgs
// (idl/codegen/gen_ros2.py; tandem/ros2/ros2_types.hpp): the same fields in the same order,
// keys as ordinary fields, so a tandem sample's CDR is the ROS 2 message's CDR. A keyed tandem
// topic becomes one ROS 2 topic per key value (tandem/vehicle_state, vehicle 1 ->
// rt/tandem/vehicle_1/state), each written by a writer of its own, made when its first sample
// arrives.
//
// Out: every sample of a route's tandem topic, decoded and written under the ROS 2 name and
// type, with ROS 2's default QoS (rmw_qos_profile_default: reliable, volatile, keep last 10)
// or the topic's own profile (without partitions: ROS 2 uses none).
// In: tandem_msgs/msg/ObstacleTrackSet on rt/tandem/external/obstacle_tracks, for the run's
// tandem/obstacle_tracks (async runs): an outside source like any other, whose source id the
// scenario declares in external_sources and whose tracks the controller validates and counts
// (TrackFusion). Nothing else comes in: a velocity command from ROS 2 is not offered.
#pragma once
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "tandem/transport/qos_loader.hpp"
#include "tandem/transport/topics.hpp"
#include "tandem/transport/transport.hpp"

namespace tandem::ros2_bridge {

enum class QosChoice { Ros2Default, Topic };

struct BridgeConfig {
  std::vector<std::string> topics;  // tandem topics to republish; empty = the generated defaults
  QosChoice qos = QosChoice::Ros2Default;
  bool obstacle_input = true;       // async runs: rt/tandem/external/obstacle_tracks into the run
  transport::RunMode mode = transport::RunMode::Async;
};

/// ROS 2's default QoS profile (rmw_qos_profile_default): reliable, volatile, keep last 10.
transport::QosProfile ros2_default_qos();

/// A bridge's settings (a deployment's "settings" object): {"topics": [...], "qos": "ros2" |
/// "topic", "inputs": ["obstacle_tracks"] or []}. Unknown keys, unknown topics, a topic ROS 2 has
/// no name for, or an input that is not offered are errors naming `where` and the JSON path.
BridgeConfig parse_settings(const nlohmann::json& settings, const std::string& where, transport::RunMode mode);

class Bridge {
 public:
  using MakeWriter = std::function<std::unique_ptr<transport::ErasedWriter>(
      const transport::TopicSpec&, const transport::TypeOps&, const transport::QosProfile&)>;

  struct Route {
    const transport::TopicInfo* info;  // the tandem topic
    transport::TypeOps ops;            // its type's (the payload layout)
    std::string pattern;               // rt/tandem/vehicle_{vehicle_id}/state
    std::string dds_type;              // tandem_msgs::msg::dds_::VehicleState_
    transport::QosProfile qos;         // of the ROS 2 writers
  };

  struct Counts {
    uint64_t forwarded = 0;    // samples written to ROS 2
    uint64_t undecodable = 0;  // tandem payloads that did not decode (not sent)
    std::map<std::string, uint64_t> per_ros2_topic;
  };

  Bridge(const BridgeConfig& config, const transport::TopicTable& table, const transport::QosProfiles& profiles,
         MakeWriter make_writer);
  ~Bridge();
  const std::vector<Route>& routes() const { return routes_; }
  /// Republishes one sample of routes()[i] on the ROS 2 topic of its key.
  void on_sample(std::size_t i, const transport::RawSample& raw);
  const Counts& counts() const { return counts_; }

  /// The inbound topic (rt/tandem/external/obstacle_tracks, tandem_msgs ObstacleTrackSet) and
  /// its QoS; the caller reads it only if config.obstacle_input.
  static transport::TopicSpec inbound_spec();
  static const char* inbound_tandem_topic() { return "tandem/obstacle_tracks"; }

 private:
  struct Forwarder;
  BridgeConfig config_;
  MakeWriter make_writer_;
  std::vector<Route> routes_;
  std::vector<std::unique_ptr<Forwarder>> forwarders_;
  Counts counts_;
};

}  // namespace tandem::ros2_bridge
