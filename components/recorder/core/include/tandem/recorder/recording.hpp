// One recording: an McapWriter with one channel per topic (omgidl schema text from the IDL,
// `cdr` messages), per-channel sequence numbers, and counts per topic and instance key, so a
// run can compare what was recorded with what the producers wrote. Middleware-free: the
// caller hands in payload bytes, keys and times.
#pragma once
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "tandem/recorder/mcap.hpp"

namespace tandem::recorder {

/// (topic, key) -> messages; the key is the instance key as text ("1", "3/7"; "" = unkeyed).
using TopicKeyCounts = std::map<std::pair<std::string, std::string>, uint64_t>;

class Recording {
 public:
  /// Opens `<path>.active` and writes the `recording` Metadata record (recording.md 3.6).
  Recording(const std::string& path, const WriterOptions& options, const StringMap& recording_metadata);

  /// A channel for `topic` of DDS type `type_name`; throws McapError if the type has no schema text.
  std::size_t add_topic(const std::string& topic, const std::string& type_name, const StringMap& channel_metadata);
  /// ROS 2's form of `topic` (tandem record --ros2): a `ros2msg` schema named `msg_name`
  /// (tandem_msgs/msg/VehicleState) with `definition` (the .msg text and its dependencies), and
  /// one channel per ROS 2 topic, made at its first message (record()'s `channel_topic`).
  std::size_t add_ros2_topic(const std::string& topic, const std::string& msg_name, const std::string& definition,
                             const StringMap& channel_metadata);
  /// `channel_topic`: for a ROS 2 topic, the channel's name (/tandem/vehicle_1/state); else unused.
  void record(std::size_t topic, const std::string& key, const uint8_t* data, std::size_t size, uint64_t log_time_ns,
              uint64_t publish_time_ns, int64_t now_mono_ns, const std::string& channel_topic = {});
  /// A further Metadata record (run configuration, QoS file, ...).
  void metadata(const std::string& name, const StringMap& values) { writer_->write_metadata(name, values); }
  /// A sample that could not be read (counted into recording_stats.invalid_samples).
  void count_invalid() { ++invalid_; }
  void tick(int64_t now_mono_ns) { writer_->flush_if_due(now_mono_ns); }
  /// Writes `recording_stats` (with `extra`), the summary, and renames the file.
  void close(const StringMap& extra);

  const TopicKeyCounts& counts() const { return counts_; }
  const McapWriter& writer() const { return *writer_; }
  uint64_t messages() const { return writer_->statistics().message_count; }

 private:
  struct Topic {
    std::string name;
    uint16_t channel;  // ROS 2 form: the schema id
    uint32_t sequence = 0;
    bool ros2 = false;
    StringMap metadata;                          // ROS 2 form: every channel's
    std::map<std::string, uint16_t> channels;   // ROS 2 form: channel by ROS 2 topic
  };
  std::unique_ptr<McapWriter> writer_;
  std::vector<Topic> topics_;
  TopicKeyCounts counts_;
  uint64_t invalid_ = 0;
  bool closed_ = false;
};

/// The producers' samples of the recorded topics, and how many of them the recording holds (per
/// topic and key at most what was written): the share an async recording reports.
struct CountTotals {
  uint64_t written = 0;
  uint64_t recorded_of_written = 0;
};
CountTotals count_totals(const TopicKeyCounts& written, const TopicKeyCounts& recorded,
                         const std::vector<std::string>& recorded_topics);

/// Compares the producers' counts with a recording's; returns one line per difference
/// (empty = identical). Only topics present in `recorded_topics` are compared.
std::vector<std::string> compare_counts(const TopicKeyCounts& written, const TopicKeyCounts& recorded,
                                        const std::vector<std::string>& recorded_topics);

}  // namespace tandem::recorder
