// Turns raw DDS samples (transport::RawSample) into a Recording: one channel per topic of the
// topic table (or a chosen subset), the MCAP timestamps of the run mode, and the instance key
// of each sample for the per-key counts. Shared by the recorder component and `tandem record`.
//
// Timestamps (docs/recording.md): in lock-step runs log_time is the simulated time of the
// frame (header.step x 1 ms; ObstacleTrack: its stamp_ns), so a recording of a run is the same
// on every placement and vendor up to the publish times; in async runs log_time is the
// reception time (CLOCK_REALTIME). publish_time is the writer's DDS source timestamp, or
// log_time when the transport has none (local).
#pragma once
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "tandem/recorder/recording.hpp"
#include "tandem/transport/topics.hpp"
#include "tandem/transport/transport.hpp"
#include "tandem/transport/vendor.hpp"

namespace tandem::recorder {

struct RecorderConfig {
  std::string path;                  // final file name; written as <path>.active until closed
  WriterOptions writer;
  transport::RunMode mode = transport::RunMode::Lockstep;
  std::vector<std::string> topics;   // empty = every topic of the table
  StringMap metadata;                // extra keys of the `recording` Metadata record
  std::vector<MetadataRecord> extra_metadata;  // further Metadata records (run configuration, QoS file)
  transport::Vendor vendor = transport::Vendor::Local;
  uint32_t domain_id = 0;
  /// ROS 2's form (tandem record --ros2): ros2msg schemas (tandem_msgs/msg/X) and ROS 2 channel
  /// names (/tandem/vehicle_1/state: one channel per key value), as a ROS 2 bag of tandem_msgs.
  bool ros2 = false;
};

/// What the recorder needs to know of one sample besides its bytes.
struct SampleMeta {
  std::string key;      // instance key text ("" unkeyed)
  int64_t step = -1;    // header.step, or -1 for types without a FrameHeader
  int64_t stamp_ns = 0; // header.stamp_ns (ObstacleTrack: stamp_ns)
  std::vector<std::pair<std::string, uint32_t>> keys;  // every @key field's value, by name
};

class RawRecorder {
 public:
  struct Topic {
    const transport::TopicInfo* info;
    transport::TypeOps ops;
    std::size_t channel;
    std::function<SampleMeta(const uint8_t*, std::size_t)> meta;  // throws xcdr1::DecodeError
    std::string ros2_pattern;  // ROS 2 form: the channel name pattern (rt/tandem/vehicle_{vehicle_id}/state)
  };

  RawRecorder(const RecorderConfig& config, const transport::TopicTable& table, const transport::QosProfiles& profiles);
  const std::vector<Topic>& topics() const { return topics_; }
  /// Records one sample of topics()[i]; `now_mono_ns` only decides when a chunk is flushed.
  void on_sample(std::size_t i, const transport::RawSample& raw, int64_t now_mono_ns);
  void tick(int64_t now_mono_ns) { recording_.tick(now_mono_ns); }
  void close(const StringMap& extra = {}) { recording_.close(extra); }
  const Recording& recording() const { return recording_; }
  std::vector<std::string> topic_names() const;

 private:
  RecorderConfig config_;
  Recording recording_;
  std::vector<Topic> topics_;
};

/// [samples per instance] How deep a recorder's own reader of `topic` runs
/// (transport::recording_reader_qos): tandem/progress 4,096 (its batches come in bursts, a window
/// of members at once); every other topic 1,000, about 1 s of a 1 kHz stream: how far the
/// recorder may fall behind (a loaded machine, a secured participant decrypting every sample)
/// before it loses the oldest sample of an instance.
int32_t recording_depth(const std::string& topic);

/// The instance-key text of a sample's first @key field (runtime::message_key), as producers count it.
std::string key_text(bool keyed, uint32_t key);

/// Counts files: one JSON object {"topic": {"key": n}} per producer component or recording.
void write_counts(const std::string& path, const TopicKeyCounts& counts);
TopicKeyCounts read_counts(const std::string& path);

/// CLOCK_MONOTONIC and CLOCK_REALTIME in ns (the shell reads the clocks, the core never does).
int64_t mono_now_ns();
int64_t real_now_ns();

}  // namespace tandem::recorder
