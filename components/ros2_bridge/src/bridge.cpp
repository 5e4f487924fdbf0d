#include "tandem/ros2_bridge/bridge.hpp"

#include <algorithm>
#include <stdexcept>

#include "tandem/ros2/ros2_types.hpp"
#include "tandem/runtime/component.hpp"
#include "tandem/transport/topic_types.hpp"

namespace tandem::ros2_bridge {

transport::QosProfile ros2_default_qos() {
  transport::QosProfile q;
  q.name = "ros2::default";
  q.reliability = transport::Reliability::Reliable;
  q.history = transport::HistoryKind::KeepLast;
  q.history_depth = 10;
  q.durability = transport::Durability::Volatile;
  q.durability_service_depth = 10;
  return q;
}

BridgeConfig parse_settings(const nlohmann::json& s, const std::string& where, transport::RunMode mode) {
  BridgeConfig c;
  c.mode = mode;
  auto fail = [&](const std::string& path, const std::string& what) {
    throw runtime::RunError(where + ": settings" + path + ": " + what);
  };
  if (!s.is_object()) fail("", "must be an object");
  for (const auto& [k, v] : s.items())
    if (k != "topics" && k != "qos" && k != "inputs")
      fail("." + k, "unknown key (known: topics, qos, inputs)");
  if (s.contains("topics")) {
    const auto& t = s.at("topics");
    if (!t.is_array()) fail(".topics", "must be an array of topic names");
    for (std::size_t i = 0; i < t.size(); ++i) {
      const std::string path = ".topics[" + std::to_string(i) + "]";
      if (!t[i].is_string()) fail(path, "must be a topic name");
      const std::string name = t[i].get<std::string>();
      if (!transport::default_topic_table().find(name)) fail(path, "'" + name + "' is not a topic of idl/topics.json");
      if (!ros2::find_ros2_topic(name)) fail(path, "'" + name + "' has no ROS 2 name");
      c.topics.push_back(name);
    }
  }
  if (s.contains("qos")) {
    const auto& q = s.at("qos");
    if (!q.is_string() || (q != "ros2" && q != "topic")) fail(".qos", "must be \"ros2\" (ROS 2's default QoS) or \"topic\" (the topic's profile)");
    c.qos = q == "ros2" ? QosChoice::Ros2Default : QosChoice::Topic;
  }
  if (s.contains("inputs")) {
    const auto& in = s.at("inputs");
    if (!in.is_array()) fail(".inputs", "must be an array");
    c.obstacle_input = false;
    for (std::size_t i = 0; i < in.size(); ++i) {
      const std::string path = ".inputs[" + std::to_string(i) + "]";
      if (in[i] == "obstacle_tracks") {
        c.obstacle_input = true;
      } else {
        fail(path, (in[i].is_string() ? "'" + in[i].get<std::string>() + "'" : in[i].dump()) +
                       " is not offered: the bridge takes only obstacle_tracks from ROS 2 (never a velocity command)");
      }
    }
  }
  return c;
}

/// One route's decoder and writers (one per ROS 2 topic, i.e. per key value).
struct Bridge::Forwarder {
  std::function<void(const transport::RawSample&)> forward;
};

Bridge::Bridge(const BridgeConfig& config, const transport::TopicTable& table, const transport::QosProfiles& profiles,
               MakeWriter make_writer)
    : config_(config), make_writer_(std::move(make_writer)) {
  std::vector<std::string> names = config.topics;
  if (names.empty())
    for (const auto& t : ros2::kRos2Topics)
      if (t.bridged_by_default) names.emplace_back(t.tandem_topic);
  for (const std::string& name : names) {
    const transport::TopicInfo& info = table.at(name);
    const ros2::Ros2Topic* rt = ros2::find_ros2_topic(name);
    const ros2::Ros2Type* ty = ros2::find_ros2_type(info.type_name);
    if (!rt || !ty) throw runtime::RunError("ros2_bridge: topic " + name + " has no ROS 2 name or type");
    transport::QosProfile q = ros2_default_qos();
    if (config.qos == QosChoice::Topic) {
      q = table.qos(name, config.mode, profiles);
      q.partitions.clear();
    }
    Route r{&info, {}, std::string(rt->pattern), std::string(ty->dds_name), q};
    auto fw = std::make_unique<Forwarder>();
    const std::size_t index = routes_.size();
    transport::with_topic_type(info.type_name, [&](auto tag) {
      using T = typename decltype(tag)::type;
      r.ops = transport::TypeOps::of<T>();
      auto sample = std::make_shared<T>();
      auto writers = std::make_shared<std::map<std::string, std::unique_ptr<transport::ErasedWriter>>>();
      fw->forward = [this, index, sample, writers](const transport::RawSample& raw) {
        try {
          transport::xcdr1::decode(raw.data, raw.size, *sample);
        } catch (const transport::xcdr1::DecodeError&) {
          ++counts_.undecodable;
          return;
        }
        std::vector<std::pair<std::string, uint32_t>> keys;
        T::visit(*sample, [&](const msg::FieldInfo& f, const auto& v) {
          using F = std::decay_t<decltype(v)>;
          if constexpr (std::is_integral_v<F>) {
            if (f.key) keys.emplace_back(f.name, static_cast<uint32_t>(v));
          }
        });
        const Route& route = routes_[index];
        const std::string topic = ros2::ros2_topic_name(route.pattern, keys);
        auto& w = (*writers)[topic];
        if (!w) w = make_writer_(transport::TopicSpec{topic, T::kTypeName, route.dds_type}, route.ops, route.qos);
        w->write(sample.get());
        ++counts_.forwarded;
        ++counts_.per_ros2_topic[topic];
      };
    });
    routes_.push_back(std::move(r));
    forwarders_.push_back(std::move(fw));
  }
}

Bridge::~Bridge() = default;

void Bridge::on_sample(std::size_t i, const transport::RawSample& raw) { forwarders_.at(i)->forward(raw); }

transport::TopicSpec Bridge::inbound_spec() {
  const ros2::Ros2Type* t = ros2::find_ros2_type(msg::ObstacleTrackSet::kTypeName);
  return transport::TopicSpec{std::string(ros2::kRos2Inbound[0].ros2_topic), msg::ObstacleTrackSet::kTypeName,
                              std::string(t->dds_name)};
}

}  // namespace tandem::ros2_bridge
