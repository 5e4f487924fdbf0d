// The recorder component (kind "recorder"): records the run's DDS traffic into an MCAP file.
//
// Consumes: every topic of idl/topics.json (or the deployment's "topics" subset) as wire
// payloads, through taps on its readers (runtime::PortSet::tap); tandem/progress with a deep
// reader (the Progress profile keeps only the latest sample per member, and the file must hold
// every batch of step digests). Produces: no topic; the file `settings.file` (default
// <run_dir>/run.mcap), written as .active and renamed at finish().
//
// Lock-step: a roster member like the others. It reads, at every step k, the 1 kHz frames of
// step k (vehicle states; hook states, load forces and the payload when a cable is in the run)
// and completes k only then, so the flow-control window holds every writer at most
// window_steps ahead of what it has recorded: nothing is overwritten before it is taken. Its
// digest covers the steps of those frames (deterministic). After the run (end_run), finish()
// takes what is still in flight (the last step's frames, the DONE Progress) until the recorded
// counts equal the producers' (single process) or nothing new arrived for 0.5 s, then closes
// the file, and writes <run_dir>/counts/recorded.json; an aborted run closes it at once.
// The recording's metadata names where the run was hosted (ComponentContext::host).
// The executor's thread only takes and counts samples and builds the open chunk; compression
// and file writes go to the writer's background thread (settings.write_queue_mib, default 64;
// 0 = on the executor's thread). Step k completes once the recorder holds k's frames, not once
// they are on disk; a writer more than its queue behind makes the recorder, and so the
// lock-step run, wait: nothing is dropped.
//
// Async: no gate (nothing waits for the recorder); every topic has a reader of its own, 1,000
// samples deep per instance and without lifespan (transport::recording_reader_qos), so that a
// late iteration loses nothing that reached the process.
#pragma once
#include <memory>
#include <optional>

#include "tandem/recorder/raw_recorder.hpp"
#include "tandem/runtime/component.hpp"

namespace tandem::recorder {

/// [MiB] The recorder's default write queue (settings.write_queue_mib).
inline constexpr double kDefaultWriteQueueMiB = 64;

class RecorderComponent final : public runtime::Component {
 public:
  explicit RecorderComponent(const runtime::ComponentContext& ctx);
  void declare_ports(runtime::PortSet& ports) override;
  void initialize(runtime::StepIO& io) override;
  void step(runtime::StepIO& io) override;
  uint64_t digest() const override { return digest_; }
  /// Done: finish() (the lock-step counts check when the whole run is here: a difference fails
  /// the run), recorded.json, and what was recorded. Aborted: close_now(), no draining (an abort
  /// must end within the lease).
  runtime::EndReport end_run(const runtime::RunEnd& end) override;

  /// Takes the samples still in flight, then closes the file (see the header comment).
  /// `expected`: the producers' counts when they are all known here; returns the differences
  /// (empty = complete). Throws McapError on a write error.
  std::vector<std::string> finish(const TopicKeyCounts* expected);
  /// Closes the file at once, without draining (an aborted run); `why` goes into recording_stats.
  void close_now(const std::string& why);
  const Recording& recording() const { return recorder_->recording(); }
  const std::string& path() const { return config_.path; }
  std::vector<std::string> topic_names() const { return recorder_->topic_names(); }

 private:
  RecorderConfig config_;
  std::string run_dir_;
  std::unique_ptr<RawRecorder> recorder_;
  runtime::PortSet* ports_ = nullptr;
  std::vector<runtime::InputHandle<msg::VehicleState>> vehicles_;
  std::vector<runtime::InputHandle<msg::HookState>> hooks_;
  std::vector<runtime::InputHandle<msg::LoadForce>> forces_;
  std::optional<runtime::InputHandle<msg::PayloadState>> payload_;
  bool has_vehicles_ = false, has_cable_ = false;
  uint64_t digest_ = 0;
  bool finished_ = false;
};

void register_recorder_component(runtime::ComponentRegistry& reg);

/// The executor's written counts (per topic and numeric key) as the recording counts them (per
/// topic and key text).
TopicKeyCounts topic_key_counts(const runtime::WrittenCounts& written);

/// The recording's counts against the producers' (topics: those the recorder records).
/// Lock-step: the flow-control window holds every writer for the recorder, so the file must hold
/// every sample, and a difference is a failure. Async: nothing holds a writer for the recorder,
/// and the streams are volatile and mostly best effort, so what was sent before its readers
/// matched, or lost on the way, is missing: the differences and the share recorded are reported,
/// and the run stands. Log lines carry no prefix.
runtime::EndReport check_recording_counts(const TopicKeyCounts& written, const TopicKeyCounts& recorded,
                                          const std::vector<std::string>& topics, transport::RunMode mode);

}  // namespace tandem::recorder
