#include "tandem/recorder/recorder_component.hpp"

#include <filesystem>
#include <sstream>

#include "tandem/common/digest.hpp"
#include "tandem/transport/qos_loader.hpp"
#include "tandem/transport/vendor.hpp"

namespace tandem::recorder {

namespace {
constexpr uint32_t kVehicles = 2;
}  // namespace

RecorderComponent::RecorderComponent(const runtime::ComponentContext& ctx) {
  const auto& s = ctx.settings;
  const runtime::HostInfo& h = ctx.host;
  run_dir_ = h.run_dir.empty() ? std::string(".") : h.run_dir;
  config_.path = s.value("file", (std::filesystem::path(run_dir_) / "run.mcap").string());
  const std::string comp = s.value("compression", std::string("zstd"));
  const auto c = parse_compression(comp);
  if (!c) throw runtime::RunError("recorder " + ctx.name + ": settings.compression '" + comp + "' is not zstd, lz4 or none");
  config_.writer.compression = *c;
  // The background writer's queue: compression and file writes leave the executor's thread;
  // beyond this many queued bytes the recorder (and so, in lock-step, the run) waits.
  const double queue_mib = s.value("write_queue_mib", kDefaultWriteQueueMiB);
  if (!(queue_mib >= 0 && queue_mib <= 4096))
    throw runtime::RunError("recorder " + ctx.name + ": settings.write_queue_mib " + std::to_string(queue_mib) +
                            " is not in [0, 4096] (0: compress and write on the executor's thread)");
  config_.writer.writer_queue_bytes = static_cast<uint64_t>(queue_mib * 1024 * 1024);
  config_.mode = ctx.mode;
  if (s.contains("topics")) config_.topics = s.at("topics").get<std::vector<std::string>>();
  config_.vendor = transport::parse_vendor(h.vendor).value_or(transport::Vendor::Local);
  config_.domain_id = h.domain_id;
  config_.metadata = {{"deployment", h.deployment},        {"deployment_file", h.deployment_file},
                      {"process", h.process},              {"scenario", h.scenario},
                      {"scenario_file", h.scenario_file},  {"run_id", std::to_string(h.run_id)},
                      {"session_id", std::to_string(h.run_id)}, {"dds_version", h.vendor_version},
                      {"component", ctx.name}};
  config_.extra_metadata.push_back({"run_config", {{"effective_config", ctx.scenario.dump()}}});
  if (!h.qos_file.empty())
    config_.extra_metadata.push_back({"qos", {{"file", h.qos_file}, {"hash64", std::to_string(h.qos_hash)}}});
  // The gate waits for a topic only if a roster member writes it: the topic table's writers
  // (idl/topics.json) say which component kinds do.
  has_vehicles_ = runtime::roster_writes(ctx.roster, "tandem/vehicle_state");
  has_cable_ = runtime::roster_writes(ctx.roster, "tandem/hook_state");
  std::filesystem::create_directories(std::filesystem::path(config_.path).parent_path().empty()
                                          ? std::filesystem::path(".")
                                          : std::filesystem::path(config_.path).parent_path());
  recorder_ = std::make_unique<RawRecorder>(config_, transport::default_topic_table(), transport::default_qos_profiles());
}

void RecorderComponent::declare_ports(runtime::PortSet& ports) {
  ports_ = &ports;
  // The gate (lock-step): the every-step frames of step k (see the header comment). Declared
  // before the taps, so each topic keeps one reader. Async runs have no gate, and nothing holds
  // an async writer back for the recorder: every topic gets a deep reader of its own (with the
  // profiles' depth 1, 2-4 % of every 1 kHz stream was lost between two late iterations).
  const bool gated = config_.mode == transport::RunMode::Lockstep;
  for (uint32_t id = 1; gated && id <= kVehicles; ++id) {
    if (has_vehicles_) vehicles_.push_back(ports.input<msg::VehicleState>("tandem/vehicle_state", {.key = id}));
    if (has_cable_) {
      hooks_.push_back(ports.input<msg::HookState>("tandem/hook_state", {.key = id}));
      forces_.push_back(ports.input<msg::LoadForce>("tandem/load_force", {.key = id}));
    }
  }
  if (gated && has_cable_) payload_ = ports.input<msg::PayloadState>("tandem/payload_state", {});
  const auto& topics = recorder_->topics();
  for (std::size_t i = 0; i < topics.size(); ++i) {
    // Lock-step keeps the gate's readers for the 1 kHz topics (the window holds their writers);
    // Progress keeps only the latest sample per member, so it always gets a deep reader.
    const bool deep = !gated || topics[i].info->name == "tandem/progress";
    ports.tap(
        topics[i].info->name, topics[i].ops,
        [this, i](const transport::RawSample& raw) { recorder_->on_sample(i, raw, mono_now_ns()); },
        deep ? recording_depth(topics[i].info->name) : 0);
  }
}

void RecorderComponent::initialize(runtime::StepIO&) { digest_ = common::Digest().u64(0).value(); }

void RecorderComponent::step(runtime::StepIO& io) {
  common::Digest d;
  d.u64(digest_).u64(io.k());
  auto frame_step = [&](const auto* m) { d.u64(m ? m->header.step : ~0ull); };
  for (const auto& h : vehicles_) frame_step(io.get(h));
  for (const auto& h : hooks_) frame_step(io.get(h));
  for (const auto& h : forces_) frame_step(io.get(h));
  if (payload_) frame_step(io.get(*payload_));
  digest_ = d.value();
  recorder_->tick(mono_now_ns());
}

std::vector<std::string> RecorderComponent::finish(const TopicKeyCounts* expected) {
  if (finished_) return {};
  finished_ = true;
  const std::vector<std::string> names = recorder_->topic_names();
  auto poll = [&] {
    for (auto& [topic, input] : ports_->topic_inputs()) input->poll([](runtime::ReceivedFrame&&) {});
  };
  const int64_t start = mono_now_ns();
  int64_t last_change = start;
  uint64_t seen = recorder_->recording().messages();
  std::vector<std::string> diffs;
  while (true) {
    poll();
    const int64_t now = mono_now_ns();
    if (recorder_->recording().messages() != seen) {
      seen = recorder_->recording().messages();
      last_change = now;
    }
    if (expected) {
      diffs = compare_counts(*expected, recorder_->recording().counts(), names);
      if (diffs.empty() && now - last_change > 100'000'000) break;
    } else if (now - last_change > 500'000'000) {
      break;
    }
    if (now - start > 10'000'000'000) break;  // what is missing now stays missing: reported below
    ports_->participant_notifier().wait_for(ports_->participant_notifier().generation(), std::chrono::milliseconds(20));
  }
  StringMap extra{{"end_time_ns", std::to_string(real_now_ns())}, {"count_check", expected ? (diffs.empty() ? "equal" : "DIFFERENT") : "not here"}};
  recorder_->close(extra);
  return diffs;
}

void RecorderComponent::close_now(const std::string& why) {
  if (finished_) return;
  finished_ = true;
  recorder_->close({{"end_time_ns", std::to_string(real_now_ns())}, {"run", why.substr(0, 500)}});
}

runtime::EndReport RecorderComponent::end_run(const runtime::RunEnd& end) {
  runtime::EndReport r;
  try {
    if (end.result.status != runtime::RunStatus::Done) {
      close_now("aborted: " + end.result.message);
      return r;
    }
    const TopicKeyCounts written = topic_key_counts(end.result.written);
    // Lock-step: drain until the counts are equal; async: until nothing new arrives.
    finish(end.whole_run_here && config_.mode == transport::RunMode::Lockstep ? &written : nullptr);
    std::filesystem::create_directories(std::filesystem::path(run_dir_) / "counts");
    write_counts((std::filesystem::path(run_dir_) / "counts" / "recorded.json").string(), recording().counts());
    const WriterQueueStats q = recording().writer().queue_stats();
    r.log.push_back("recorded " + std::to_string(recording().messages()) + " messages, " +
                    std::to_string(std::filesystem::file_size(path())) + " bytes: " + path());
    if (config_.writer.writer_queue_bytes > 0)
      r.log.push_back("recorder write queue: at most " + std::to_string(q.max_queued_bytes) + " bytes queued, " +
                      std::to_string(q.waits) + " waits for room");
    // With producers in other processes, tandem launch checks once every process has ended.
    if (end.whole_run_here) {
      runtime::EndReport check = check_recording_counts(written, recording().counts(), topic_names(), config_.mode);
      r.log.insert(r.log.end(), check.log.begin(), check.log.end());
      r.failure = check.failure;
    }
  } catch (const std::exception& e) {
    r.failure = std::string("recorder: ") + e.what();
  }
  return r;
}

TopicKeyCounts topic_key_counts(const runtime::WrittenCounts& written) {
  TopicKeyCounts c;
  const auto& table = transport::default_topic_table();
  for (const auto& [tk, n] : written) {
    const transport::TopicInfo* info = table.find(tk.first);
    c[{tk.first, key_text(info && info->keyed(), tk.second)}] += n;
  }
  return c;
}

runtime::EndReport check_recording_counts(const TopicKeyCounts& written, const TopicKeyCounts& recorded,
                                          const std::vector<std::string>& topics, transport::RunMode mode) {
  runtime::EndReport r;
  const std::vector<std::string> diffs = compare_counts(written, recorded, topics);
  if (diffs.empty()) {
    r.log.push_back("recording complete: every producer's count per topic and key recorded");
    return r;
  }
  if (mode == transport::RunMode::Lockstep) {
    for (const auto& d : diffs) r.log.push_back("RECORDING INCOMPLETE: " + d);
    r.failure = "the lock-step recording misses " + std::to_string(diffs.size()) + " producer counts";
    return r;
  }
  const CountTotals t = count_totals(written, recorded, topics);
  for (const auto& d : diffs) r.log.push_back("async recording: " + d);
  const double pct =
      t.written ? 100.0 * static_cast<double>(t.recorded_of_written) / static_cast<double>(t.written) : 100.0;
  std::ostringstream line;
  line << "async recording: " << t.recorded_of_written << " of the " << t.written << " samples the producers wrote ("
       << pct << " %); an async run does not hold its writers for the recorder";
  r.log.push_back(line.str());
  return r;
}

void register_recorder_component(runtime::ComponentRegistry& reg) {
  reg.add("recorder", [](const runtime::ComponentContext& ctx) { return std::make_unique<RecorderComponent>(ctx); });
}

}  // namespace tandem::recorder
