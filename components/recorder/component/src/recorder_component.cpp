#include "tandem/recorder/recorder_component.hpp"

#include <filesystem>

#include "tandem/runtime/digest.hpp"
#include "tandem/transport/qos_loader.hpp"

namespace tandem::recorder {

namespace {
constexpr uint32_t kVehicles = 2;
}  // namespace

RecorderComponent::RecorderComponent(const runtime::ComponentContext& ctx) {
  const auto& s = ctx.settings;
  const std::string run_dir = s.value("run_dir", std::string("."));
  config_.path = s.value("file", (std::filesystem::path(run_dir) / "run.mcap").string());
  const std::string comp = s.value("compression", std::string("zstd"));
  const auto c = parse_compression(comp);
  if (!c) throw runtime::RunError("recorder " + ctx.name + ": settings.compression '" + comp + "' is not zstd, lz4 or none");
  config_.writer.compression = *c;
  config_.mode = ctx.mode;
  if (s.contains("topics")) config_.topics = s.at("topics").get<std::vector<std::string>>();
  if (s.contains("recording")) {
    for (const auto& [k, v] : s.at("recording").items()) {
      if (k == "vendor") config_.vendor = transport::parse_vendor(v.get<std::string>()).value_or(transport::Vendor::Local);
      else if (k == "domain_id") config_.domain_id = v.get<uint32_t>();
      else config_.metadata[k] = v.is_string() ? v.get<std::string>() : v.dump();
    }
  }
  config_.metadata["component"] = ctx.name;
  config_.extra_metadata.push_back({"run_config", {{"effective_config", ctx.scenario.dump()}}});
  if (s.contains("qos_file")) config_.extra_metadata.push_back({"qos", {{"file", s.at("qos_file").get<std::string>()},
                                                                       {"hash64", s.value("qos_hash", std::string())}}});
  for (const auto& m : ctx.roster) {
    has_vehicles_ = has_vehicles_ || m.kind == "helicopter" || m.kind == "kinematic";
    has_cable_ = has_cable_ || m.kind == "cable";
  }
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

void RecorderComponent::initialize(runtime::StepIO&) { digest_ = runtime::Digest().u64(0).value(); }

void RecorderComponent::step(runtime::StepIO& io) {
  runtime::Digest d;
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

void register_recorder_component(runtime::ComponentRegistry& reg) {
  reg.add("recorder", [](const runtime::ComponentContext& ctx) { return std::make_unique<RecorderComponent>(ctx); });
}

}  // namespace tandem::recorder
