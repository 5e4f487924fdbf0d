#include "tandem/recorder/raw_recorder.hpp"

#include <unistd.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tandem/ros2/ros2_types.hpp"
#include "tandem/runtime/component.hpp"
#include "tandem/transport/topic_types.hpp"

namespace tandem::recorder {

int64_t mono_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
int64_t real_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string key_text(bool keyed, uint32_t key) { return keyed ? std::to_string(key) : std::string(); }

int32_t recording_depth(const std::string& topic) { return topic == "tandem/progress" ? 4096 : 1000; }

namespace {

const char* to_text(transport::Reliability r) { return r == transport::Reliability::Reliable ? "reliable" : "best_effort"; }
const char* to_text(transport::Durability d) {
  return d == transport::Durability::TransientLocal ? "transient_local" : "volatile";
}

std::string hostname() {
  char b[256] = {};
  ::gethostname(b, sizeof b - 1);
  return b;
}

}  // namespace

RawRecorder::RawRecorder(const RecorderConfig& config, const transport::TopicTable& table,
                         const transport::QosProfiles& profiles)
    : config_(config), recording_(config.path, config.writer, [&] {
        StringMap m = config.metadata;
        m["recorder"] = "tandem-recorder";
        m["recorder_version"] = "0.1";
        m["dds_vendor"] = transport::to_string(config.vendor);
        m["domain_id"] = std::to_string(config.domain_id);
        m["host"] = hostname();
        m["mode"] = transport::to_string(config.mode);
        m["start_time_ns"] = std::to_string(real_now_ns());
        m["file_index"] = "0";
        m["log_time"] = config.mode == transport::RunMode::Lockstep ? "simulation time: header.step x 1 ms"
                                                                    : "reception time, CLOCK_REALTIME ns";
        m["publish_time"] = "DDS source timestamp (log_time where the transport has none)";
        return m;
      }()) {
  for (const auto& md : config.extra_metadata) recording_.metadata(md.name, md.values);
  std::vector<const transport::TopicInfo*> chosen;
  if (config.topics.empty()) {
    for (const auto& t : table.topics()) chosen.push_back(&t);
  } else {
    for (const auto& name : config.topics) chosen.push_back(&table.at(name));  // throws naming the known topics
  }
  for (const transport::TopicInfo* info : chosen) {
    Topic t{info, {}, 0, {}};
    const bool found = transport::with_topic_type(info->type_name, [&](auto tag) {
      using T = typename decltype(tag)::type;
      t.ops = transport::TypeOps::of<T>();
      t.meta = [](const uint8_t* d, std::size_t n) {
        T m;
        transport::xcdr1::decode(d, n, m);
        SampleMeta out;
        out.key = key_text(T::kKeyed, runtime::message_key(m));
        T::visit(m, [&](const msg::FieldInfo& f, const auto& v) {
          using F = std::decay_t<decltype(v)>;
          if constexpr (std::is_integral_v<F>) {
            if (f.key) out.keys.emplace_back(f.name, static_cast<uint32_t>(v));
          }
        });
        if constexpr (runtime::FramedMessage<T>) {
          out.step = static_cast<int64_t>(m.header.step);
          out.stamp_ns = m.header.stamp_ns;
        } else if constexpr (requires { m.stamp_ns; }) {
          out.stamp_ns = m.stamp_ns;
        }
        return out;
      };
    });
    if (!found) throw McapError(config.path + ": topic '" + info->name + "' has type '" + info->type_name + "', which is no topic type");
    const transport::QosProfile& q = table.qos(info->name, config.mode, profiles);
    std::string partitions;  // the reader's: comma-separated, "" first on a partitioned topic
    const std::vector<std::string> reader_partitions = info->reader_partitions();
    for (std::size_t i = 0; i < reader_partitions.size(); ++i) partitions += (i ? "," : "") + reader_partitions[i];
    StringMap md{{"dds.reliability", to_text(q.reliability)},
                 {"dds.durability", to_text(q.durability)},
                 {"dds.history", q.history == transport::HistoryKind::KeepAll ? "keep_all" : "keep_last"},
                 {"dds.history_depth", std::to_string(q.history_depth)},
                 {"dds.ownership", "shared"},
                 {"dds.partitions", partitions},
                 {"dds.domain_id", std::to_string(config.domain_id)},
                 {"dds.keyed", info->keyed() ? "true" : "false"},
                 {"dds.vendor", transport::to_string(config.vendor)},
                 {"dds.qos_profile", q.name}};
    if (config.ros2) {
      const ros2::Ros2Topic* rt = ros2::find_ros2_topic(info->name);
      const ros2::Ros2Type* ty = ros2::find_ros2_type(info->type_name);
      if (!rt || !ty) throw McapError(config.path + ": topic '" + info->name + "' has no ROS 2 name");
      t.ros2_pattern = std::string(rt->pattern);
      md["ros2.type"] = std::string(ty->msg_name);
      t.channel = recording_.add_ros2_topic(info->name, std::string(ty->msg_name), std::string(ty->schema), md);
    } else {
      t.channel = recording_.add_topic(info->name, info->type_name, md);
    }
    topics_.push_back(std::move(t));
  }
}

std::vector<std::string> RawRecorder::topic_names() const {
  std::vector<std::string> v;
  for (const auto& t : topics_) v.push_back(t.info->name);
  return v;
}

void RawRecorder::on_sample(std::size_t i, const transport::RawSample& raw, int64_t now_mono_ns) {
  const Topic& t = topics_.at(i);
  SampleMeta meta;
  try {
    meta = t.meta(raw.data, raw.size);
  } catch (const transport::xcdr1::DecodeError&) {
    // Recorded all the same (the file keeps what was on the wire), but counted as invalid.
    recording_.count_invalid();
  }
  uint64_t log_time;
  if (config_.mode == transport::RunMode::Lockstep)
    log_time = meta.step >= 0 ? static_cast<uint64_t>(meta.step) * 1'000'000u : static_cast<uint64_t>(std::max<int64_t>(meta.stamp_ns, 0));
  else
    log_time = static_cast<uint64_t>(raw.reception_timestamp_ns);
  const uint64_t publish_time = raw.source_timestamp_ns >= 0 ? static_cast<uint64_t>(raw.source_timestamp_ns) : log_time;
  std::string channel_topic;
  if (!t.ros2_pattern.empty()) {
    if (meta.keys.empty() && t.info->keyed()) {
      recording_.count_invalid();  // undecodable: no key, so no ROS 2 channel; not recorded
      return;
    }
    channel_topic = ros2::ros2_topic_name(t.ros2_pattern, meta.keys).substr(2);  // rt/tandem/... -> /tandem/...
  }
  recording_.record(t.channel, meta.key, raw.data, raw.size, log_time, publish_time, now_mono_ns, channel_topic);
}

void write_counts(const std::string& path, const TopicKeyCounts& counts) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [tk, n] : counts) j[tk.first][tk.second] = n;
  std::ofstream f(path, std::ios::trunc);
  f << j.dump(1) << "\n";
  if (!f) throw McapError(path + ": cannot write counts");
}

TopicKeyCounts read_counts(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw McapError(path + ": cannot read counts");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(f);
  } catch (const std::exception& e) {
    throw McapError(path + ": " + e.what());
  }
  TopicKeyCounts c;
  for (const auto& [topic, keys] : j.items())
    for (const auto& [key, n] : keys.items()) c[{topic, key}] += n.get<uint64_t>();
  return c;
}

}  // namespace tandem::recorder
