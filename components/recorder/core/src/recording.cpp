#include "tandem/recorder/recording.hpp"

#include <algorithm>

#include "tandem/recorder/schemas.hpp"

namespace tandem::recorder {

Recording::Recording(const std::string& path, const WriterOptions& options, const StringMap& recording_metadata)
    : writer_(std::make_unique<McapWriter>(path, options)) {
  writer_->write_metadata("recording", recording_metadata);
}

std::size_t Recording::add_topic(const std::string& topic, const std::string& type_name,
                                 const StringMap& channel_metadata) {
  const std::string_view text = schema_text(type_name);
  if (text.empty()) throw McapError(writer_->path() + ": topic '" + topic + "': type '" + type_name + "' has no schema text");
  const uint16_t schema = writer_->add_schema(type_name, "omgidl", std::string(text));
  StringMap md = channel_metadata;
  md["dds.type_name"] = type_name;
  topics_.push_back({topic, writer_->add_channel(schema, topic, "cdr", md)});
  return topics_.size() - 1;
}

std::size_t Recording::add_ros2_topic(const std::string& topic, const std::string& msg_name,
                                      const std::string& definition, const StringMap& channel_metadata) {
  Topic t{topic, writer_->add_schema(msg_name, "ros2msg", definition)};
  t.ros2 = true;
  t.metadata = channel_metadata;
  t.metadata["tandem.topic"] = topic;
  topics_.push_back(std::move(t));
  return topics_.size() - 1;
}

void Recording::record(std::size_t topic, const std::string& key, const uint8_t* data, std::size_t size,
                       uint64_t log_time_ns, uint64_t publish_time_ns, int64_t now_mono_ns,
                       const std::string& channel_topic) {
  Topic& t = topics_.at(topic);
  uint16_t channel = t.channel;
  if (t.ros2) {
    auto it = t.channels.find(channel_topic);
    if (it == t.channels.end())
      it = t.channels.emplace(channel_topic, writer_->add_channel(t.channel, channel_topic, "cdr", t.metadata)).first;
    channel = it->second;
  }
  writer_->write_message(channel, ++t.sequence, log_time_ns, publish_time_ns, data, size, now_mono_ns);
  ++counts_[{t.name, key}];
}

void Recording::close(const StringMap& extra) {
  if (closed_) return;
  closed_ = true;
  StringMap stats = extra;
  stats["invalid_samples"] = std::to_string(invalid_);
  stats["dropped_total"] = "0";  // a full write queue makes the caller wait: every sample taken is written
  stats["closed_cleanly"] = "true";
  stats["message_count"] = std::to_string(writer_->statistics().message_count);
  for (const auto& [tk, n] : counts_) stats["count." + tk.first + (tk.second.empty() ? "" : "#" + tk.second)] = std::to_string(n);
  writer_->write_metadata("recording_stats", stats);
  writer_->close();
}

namespace {
bool in_scope(const std::vector<std::string>& recorded_topics, const std::string& topic) {
  return std::find(recorded_topics.begin(), recorded_topics.end(), topic) != recorded_topics.end();
}
}  // namespace

CountTotals count_totals(const TopicKeyCounts& written, const TopicKeyCounts& recorded,
                         const std::vector<std::string>& recorded_topics) {
  CountTotals t;
  for (const auto& [tk, n] : written) {
    if (!in_scope(recorded_topics, tk.first)) continue;
    const auto it = recorded.find(tk);
    t.written += n;
    t.recorded_of_written += it == recorded.end() ? 0 : std::min(it->second, n);
  }
  return t;
}

std::vector<std::string> compare_counts(const TopicKeyCounts& written, const TopicKeyCounts& recorded,
                                        const std::vector<std::string>& recorded_topics) {
  std::vector<std::string> diffs;
  auto name = [](const std::pair<std::string, std::string>& tk) {
    return tk.first + (tk.second.empty() ? "" : " key " + tk.second);
  };
  for (const auto& [tk, n] : written) {
    if (!in_scope(recorded_topics, tk.first)) continue;
    const auto it = recorded.find(tk);
    const uint64_t got = it == recorded.end() ? 0 : it->second;
    if (got != n) diffs.push_back(name(tk) + ": producers wrote " + std::to_string(n) + ", recorded " + std::to_string(got));
  }
  auto produced = [&](const std::string& t) {
    return std::any_of(written.begin(), written.end(), [&](const auto& kv) { return kv.first.first == t; });
  };
  for (const auto& [tk, n] : recorded)
    if (in_scope(recorded_topics, tk.first) && produced(tk.first) && !written.count(tk))
      diffs.push_back(name(tk) + ": recorded " + std::to_string(n) + ", but no producer of this run wrote it");
  return diffs;
}

}  // namespace tandem::recorder
