// `tandem replay FILE`: republishes a recording on either vendor.
//
// Pace: the recorded pace (--rate 1, the default), a factor (--rate X), or as fast as possible
// in log-time order (--asap; in lock-step recordings log time is step x 1 ms, so this is step
// order). --paced-by NAMES replays into live lock-step components: their own outputs and
// Progress are not replayed, and a frame of step s waits until every named member has
// completed s - 1 - --window (as the lock-step window holds any producer), so none of the
// consumers' KEEP_LAST histories can overflow. --window defaults to the recorded run's
// lockstep.window_steps: the replayed members' Progress then comes as early as it could in the
// run (a member's first recorded Progress may be its first batch, progress_every_steps in,
// when the recorder matched it after its READY; a narrower window than the run's would hold
// that Progress back from live members still waiting to hear every member). Filters:
// --topics, --exclude-topics, and a time range --start-s/--end-s (seconds of log time from the
// first message).
//
// The recorded payloads are decoded with the neutral XCDR1 decoder (tandem/transport/xcdr1.hpp)
// and written through the typed path; since every type is @final XCDR1, the vendor puts the
// recorded body back on the wire byte for byte (tests/transport/raw_sample_test.cpp, and the
// replay tests compare what an external subscriber of the other vendor records). A payload
// that does not decode (a corrupted recording) is not sent: it is counted per topic and the
// count and the first error are printed; every other sample is replayed as recorded.
#include <algorithm>
#include <chrono>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <thread>

#include "deployment.hpp"
#include "tandem/recorder/mcap.hpp"
#include "tandem/runtime/component.hpp"
#include "tandem/transport/qos_loader.hpp"
#include "tandem/transport/topic_types.hpp"
#include "tandem/transport/vendor.hpp"
#include "verb.hpp"

namespace tandem::app {

namespace {

struct ReplayArgs {
  std::string file;
  std::optional<std::string> dds;
  uint32_t domain = 0;
  double rate = 1.0;
  bool asap = false;
  std::vector<std::string> topics, exclude;
  std::optional<double> start_s, end_s;
  std::vector<std::string> paced_by;
  std::optional<int64_t> window;  // default: the recorded run's lockstep.window_steps
  std::optional<std::string> mode;
  double linger_s = 1.0;
  double timeout_s = 60.0;
};

struct Channel {
  std::string topic;
  bool skip = false;
  std::function<void(const uint8_t*, std::size_t)> write;
  std::function<void(const uint8_t*, std::size_t)> check;                 // throws DecodeError
  std::function<int64_t(const uint8_t*, std::size_t)> step_of;             // -1: no FrameHeader
  std::function<int64_t(const uint8_t*, std::size_t)> progress_component;  // Progress only
  std::unique_ptr<transport::ErasedWriter> writer;
};

struct Msg {
  uint64_t log_time;
  uint16_t channel;
  std::vector<uint8_t> data;
};

/// The QoS profiles' mode: --mode, else the recording's, else lock-step.
transport::RunMode recording_mode(const recorder::McapReader& r, const ReplayArgs& a) {
  std::string mode_text = a.mode.value_or("");
  for (const auto& m : r.metadata())
    if (m.name == "recording" && mode_text.empty() && m.values.count("mode")) mode_text = m.values.at("mode");
  const auto mode = transport::parse_run_mode(mode_text.empty() ? "lockstep" : mode_text);
  if (!mode) throw std::runtime_error(a.file + ": recording metadata mode '" + mode_text + "' is neither lockstep nor async");
  return *mode;
}

/// A typed writer for `ch`'s topic: the recorded payload is decoded and written through the
/// typed path (see the header comment).
void open_writer(Channel& ch, const std::string& type_name, transport::Participant& participant, transport::RunMode mode,
                 const std::string& file) {
  const transport::TopicTable& table = transport::default_topic_table();
  const transport::QosProfiles& profiles = transport::default_qos_profiles();
  const transport::TopicInfo* info = table.find(ch.topic);
  const bool ok = transport::with_topic_type(type_name, [&](auto tag) {
    using T = typename decltype(tag)::type;
    const transport::QosProfile q =
        info ? table.qos(ch.topic, mode, profiles) : table.qos(table.by_type(T::kTypeName).at(0)->name, mode, profiles);
    ch.writer = participant.create_writer_erased(transport::TopicSpec{ch.topic, T::kTypeName}, transport::TypeOps::of<T>(), q);
    transport::ErasedWriter* w = ch.writer.get();
    ch.write = [w](const uint8_t* d, std::size_t n) {
      T m;
      transport::xcdr1::decode(d, n, m);
      w->write(&m);
    };
    ch.check = [](const uint8_t* d, std::size_t n) {
      T m;
      transport::xcdr1::decode(d, n, m);
    };
    ch.step_of = [](const uint8_t* d, std::size_t n) -> int64_t {
      if constexpr (runtime::FramedMessage<T>) {
        T m;
        transport::xcdr1::decode(d, n, m);
        return static_cast<int64_t>(m.header.step);
      }
      return -1;
    };
    if constexpr (std::is_same_v<T, msg::Progress>)
      ch.progress_component = [](const uint8_t* d, std::size_t n) -> int64_t {
        msg::Progress m;
        transport::xcdr1::decode(d, n, m);
        return m.component_id;
      };
  });
  if (!ok) throw std::runtime_error(file + ": channel '" + ch.topic + "' has type '" + type_name + "', which is no tandem topic type");
}

/// The recording's channels, with a writer for each chosen one (--topics, --exclude-topics).
std::map<uint16_t, Channel> open_channels(const recorder::McapReader& r, const ReplayArgs& a,
                                          transport::Participant& participant, transport::RunMode mode) {
  std::map<uint16_t, Channel> channels;
  for (const auto& [id, c] : r.channels()) {
    Channel ch;
    ch.topic = c.topic;
    const bool chosen = a.topics.empty() || std::find(a.topics.begin(), a.topics.end(), c.topic) != a.topics.end();
    const bool excluded = std::find(a.exclude.begin(), a.exclude.end(), c.topic) != a.exclude.end();
    ch.skip = !chosen || excluded;
    if (!ch.skip) {
      const auto s = r.schemas().find(c.schema_id);
      if (s == r.schemas().end()) throw std::runtime_error(a.file + ": channel '" + c.topic + "' has no schema; cannot replay it");
      if (c.message_encoding != "cdr") throw std::runtime_error(a.file + ": channel '" + c.topic + "' is not cdr");
      open_writer(ch, s->second.name, participant, mode, a.file);
    }
    channels.emplace(id, std::move(ch));
  }
  return channels;
}

/// The samples left out because their payload does not decode: per topic, and the first error.
struct Rejected {
  std::map<std::string, uint64_t> per_topic;
  std::string first_error;
  uint64_t total() const {
    uint64_t n = 0;
    for (const auto& [topic, count] : per_topic) n += count;
    return n;
  }
};

/// What --paced-by takes from the recorded RunConfig.
struct RecordedRun {
  std::map<std::string, uint32_t> roster;  // name -> component id
  std::optional<int64_t> window_steps;     // lockstep.window_steps of its effective configuration
};

/// The window a run without lockstep.window_steps in its RunConfig gets.
constexpr int64_t kDefaultReplayWindow = 16;

/// The messages to replay in log-time order (--start-s, --end-s), the recorded run (from its
/// RunConfig) for --paced-by, and the undecodable ones left out.
std::vector<Msg> collect_messages(const recorder::McapReader& r, const std::map<uint16_t, Channel>& channels,
                                  const ReplayArgs& a, RecordedRun& run, Rejected& rejected) {
  std::vector<Msg> msgs;
  uint64_t first = UINT64_MAX;
  r.for_each_message([&](const recorder::MessageView& m) { first = std::min(first, m.log_time); });
  r.for_each_message([&](const recorder::MessageView& m) {
    const auto& ch = channels.at(m.channel_id);
    if (ch.topic == "tandem/run_config") {
      msg::RunConfig rc;
      try {
        transport::xcdr1::decode(m.data, m.size, rc);
        for (const auto& e : rc.roster) run.roster[e.name] = e.component_id;
        const auto config = nlohmann::json::parse(rc.config_json, nullptr, /*allow_exceptions=*/false);
        const auto lockstep = config.is_object() ? config.find("lockstep") : config.end();
        if (lockstep != config.end() && lockstep->is_object()) {
          const auto w = lockstep->find("window_steps");
          if (w != lockstep->end() && w->is_number_unsigned()) run.window_steps = w->get<int64_t>();
        }
      } catch (const transport::xcdr1::DecodeError&) {
      }
    }
    if (ch.skip) return;
    const double t = static_cast<double>(m.log_time - first) * 1e-9;
    if ((a.start_s && t < *a.start_s) || (a.end_s && t > *a.end_s)) return;
    try {
      ch.check(m.data, m.size);
    } catch (const transport::xcdr1::DecodeError& e) {
      ++rejected.per_topic[ch.topic];
      if (rejected.first_error.empty())
        rejected.first_error = "message " + std::to_string(m.sequence) + " of " + ch.topic + ": " + e.what();
      return;
    }
    msgs.push_back({m.log_time, m.channel_id, std::vector<uint8_t>(m.data, m.data + m.size)});
  });
  std::stable_sort(msgs.begin(), msgs.end(), [](const Msg& x, const Msg& y) { return x.log_time < y.log_time; });
  return msgs;
}

/// --paced-by: the live lock-step members the replay feeds, and their Progress.
class LivePacing {
 public:
  LivePacing(const ReplayArgs& a, const RecordedRun& run, transport::Participant& participant, transport::RunMode mode)
      : participant_(participant),
        window_(a.window.value_or(run.window_steps.value_or(kDefaultReplayWindow))),
        timeout_s_(a.timeout_s) {
    for (const auto& name : a.paced_by) {
      const auto it = run.roster.find(name);
      if (it == run.roster.end()) throw std::runtime_error("--paced-by " + name + ": no such member in the recording's RunConfig roster");
      live_.insert(it->second);
    }
    if (!live_.empty())
      progress_ = participant.create_reader<msg::Progress>(
          "tandem/progress", transport::default_topic_table().qos("tandem/progress", mode, transport::default_qos_profiles()));
  }
  bool empty() const { return live_.empty(); }
  std::size_t size() const { return live_.size(); }
  bool is_live(uint32_t id) const { return live_.count(id) != 0; }

  /// Waits until a frame of `step` is within the window of the slowest live member.
  void wait_for(int64_t step) {
    const auto waited_since = std::chrono::steady_clock::now();
    while (step >= 0) {
      poll();
      const int64_t slowest = slowest_live();
      if (step - 1 - window_ <= slowest || (slowest == -2 && step - 1 - window_ < 0)) return;
      if (std::chrono::steady_clock::now() - waited_since > std::chrono::duration<double>(timeout_s_))
        throw std::runtime_error("replay: no progress of the live members for " + std::to_string(timeout_s_) +
                                 " s at step " + std::to_string(step));
      const uint64_t gen = participant_.notifier().generation();
      participant_.notifier().wait_for(gen, std::chrono::milliseconds(5));
    }
  }
  bool all_done() {
    poll();
    return std::all_of(live_.begin(), live_.end(), [&](uint32_t id) {
      return progress_of_.count(id) && progress_of_[id].state == msg::ProgressState::PROGRESS_DONE;
    });
  }

 private:
  void poll() {
    progress_.take_each([&](const msg::Progress& p) {
      if (!live_.count(p.component_id)) return;
      if (p.state == msg::ProgressState::PROGRESS_ABORT)
        throw std::runtime_error("live member " + std::to_string(p.component_id) + " aborted: " + p.reason);
      progress_of_[p.component_id] = p;
    });
  }
  /// -2 until every live member was heard.
  int64_t slowest_live() const {
    int64_t s = INT64_MAX;
    for (uint32_t id : live_) {
      const auto it = progress_of_.find(id);
      if (it == progress_of_.end()) return -2;
      if (it->second.state != msg::ProgressState::PROGRESS_DONE) s = std::min(s, it->second.last_completed_step);
    }
    return s;
  }
  transport::Participant& participant_;
  int64_t window_;
  double timeout_s_;
  std::set<uint32_t> live_;
  transport::Reader<msg::Progress> progress_;
  std::map<uint32_t, msg::Progress> progress_of_;
};

int replay(const ReplayArgs& a) {
  const recorder::McapReader r = recorder::McapReader::open(a.file);
  const transport::RunMode mode = recording_mode(r, a);
  const transport::Vendor vendor = resolve_vendor("default", a.dds, "tandem replay --dds");
  transport::ParticipantOptions po;
  po.vendor = vendor;
  po.domain_id = a.domain;
  po.name = "tandem-replay";
  auto participant = transport::make_participant(po);
  std::map<uint16_t, Channel> channels = open_channels(r, a, *participant, mode);
  RecordedRun run;
  Rejected rejected;
  const std::vector<Msg> msgs = collect_messages(r, channels, a, run, rejected);
  if (rejected.total() > 0) {
    std::cerr << "replay: " << a.file << ": " << rejected.total() << " undecodable samples not sent (";
    bool first = true;
    for (const auto& [topic, count] : rejected.per_topic) {
      std::cerr << (first ? "" : ", ") << topic << " " << count;
      first = false;
    }
    std::cerr << "); first: " << rejected.first_error << "\n";
  }
  LivePacing live(a, run, *participant, mode);

  std::cerr << "replay: " << msgs.size() << " messages on " << transport::to_string(vendor) << " domain " << a.domain
            << (a.asap ? ", as fast as possible" : ", rate " + std::to_string(a.rate))
            << (live.empty() ? "" : ", paced by " + std::to_string(live.size()) + " live member(s)") << "\n";
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t sent = 0;
  for (const Msg& m : msgs) {
    Channel& ch = channels.at(m.channel);
    if (ch.progress_component && live.is_live(static_cast<uint32_t>(ch.progress_component(m.data.data(), m.data.size())))) continue;
    if (!live.empty()) {
      live.wait_for(ch.step_of(m.data.data(), m.data.size()));
    } else if (!a.asap) {
      // Absolute deadlines from the first message: no drift from accumulated sleeps.
      std::this_thread::sleep_until(t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                             std::chrono::duration<double>(static_cast<double>(m.log_time - msgs.front().log_time) * 1e-9 / a.rate)));
    }
    ch.write(m.data.data(), m.data.size());
    ++sent;
  }
  // Give reliable readers time to get the last samples; with live members, until they are done.
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(live.empty() ? a.linger_s : a.timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (!live.empty() && live.all_done()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::cerr << "replay: " << sent << " messages sent in "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s\n";
  return 0;
}

}  // namespace

Verb add_replay_verb(CLI::App& app) {
  auto a = std::make_shared<ReplayArgs>();
  auto* cmd = app.add_subcommand("replay", "republish an MCAP recording on a DDS domain");
  cmd->add_option("FILE", a->file, "the .mcap file")->required();
  cmd->add_option("--dds", a->dds, "fastdds or cyclonedds (default: $TANDEM_DDS, else cyclonedds)")
      ->check(CLI::IsMember({"fastdds", "cyclonedds", "local"}));
  cmd->add_option("--domain", a->domain, "DDS domain id")->check(CLI::Range(0, 232));
  cmd->add_option("--rate", a->rate, "pace factor: 1 = the recorded pace, 2 = twice as fast")->check(CLI::PositiveNumber);
  cmd->add_flag("--asap", a->asap, "as fast as possible, in log-time (lock-step: step) order");
  cmd->add_option("--topics", a->topics, "replay only these topics")->delimiter(',');
  cmd->add_option("--exclude-topics", a->exclude, "do not replay these topics")->delimiter(',');
  cmd->add_option("--start-s", a->start_s, "skip messages before this many seconds of log time from the first");
  cmd->add_option("--end-s", a->end_s, "stop after this many seconds of log time from the first");
  cmd->add_option("--paced-by", a->paced_by, "live lock-step members (names in the recording's roster) to replay into")->delimiter(',');
  cmd->add_option("--window", a->window, "with --paced-by: steps the replay may run ahead of the live members (default: the recorded run's "
                  "lockstep.window_steps)")->check(CLI::Range(0, 40));
  cmd->add_option("--mode", a->mode, "lockstep or async QoS profiles (default: the recording's mode)")
      ->check(CLI::IsMember({"lockstep", "async"}));
  cmd->add_option("--linger-s", a->linger_s, "seconds to keep the writers after the last message");
  cmd->add_option("--timeout-s", a->timeout_s, "with --paced-by: give up when the live members make no progress this long");
  return {cmd, [a] {
            try {
              return replay(*a);
            } catch (const recorder::McapError& e) {
              std::cerr << "replay: " << e.what() << "\n";
              return 1;
            } catch (const std::exception& e) {
              std::cerr << "replay: error: " << e.what() << "\n";
              return 1;
            }
          }};
}

}  // namespace tandem::app
