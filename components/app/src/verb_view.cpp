// `tandem view`: serves a run live, or a recording, over the Foxglove WebSocket protocol
// (foxglove.websocket.v1) for Foxglove, Lichtblick or tandem's own page (docs/live-view.md).
//
// Live (`--dds V --domain N`): joins the domain with one reader per tandem topic (or --topics)
// and passes every sample's wire bytes (the recorder's raw-sample path: 4-byte encapsulation
// header + XCDR1 body, as the vendor received them) as a `cdr` message on a channel whose schema
// is the same omgidl text the recorder writes into MCAP. It is no member of the run: nothing waits
// for it, its readers keep the latest 100 samples per instance (KEEP_LAST), and each client's queue
// is bounded (ws_server.hpp), so a viewer never holds up a lock-step run. Message timestamps are
// the recorder's log times (lock-step: simulated time, header.step x 1 ms; async: reception
// time), and in lock-step runs `time` messages carry the simulated time.
//
// From a file (`tandem view FILE.mcap`): the file's channels and schemas, its messages in file
// order at the recorded pace (--rate, --loop), starting once a client is connected.
//
// Both add the derived channels tandem/scene (foxglove.SceneUpdate, JSON) at --scene-rate-hz of log
// time and tandem/live (the live page's plots and status, JSON) at 10 Hz (core:
// tandem/view/scene.hpp), and decimate every (channel, instance key) to
// --max-rate-hz of log time (0 = everything).
//
// Client publishing (live, --allow-publish): a client may advertise tandem/obstacle_track (JSON)
// and nothing else (core: tandem/view/client_tracks.hpp); each of its messages is parsed and
// checked there, and written to the domain with the writer QoS `tandem inject` uses; a refused
// message is answered with a status error naming the field, and counted by cause.
#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>

#include "child_process.hpp"
#include "deployment.hpp"
#include "security_plan.hpp"
#include "tandem/recorder/mcap.hpp"
#include "tandem/recorder/raw_recorder.hpp"
#include "tandem/recorder/schemas.hpp"
#include "tandem/runtime/ports.hpp"
#include "tandem/transport/qos_loader.hpp"
#include "tandem/transport/topic_types.hpp"
#include "tandem/transport/topics.hpp"
#include "tandem/transport/vendor.hpp"
#include "tandem/transport/wall_clock.hpp"
#include "tandem/view/client_tracks.hpp"
#include "tandem/view/scene.hpp"
#include "tandem/view/ws_server.hpp"
#include "verb.hpp"
#include "view_child.hpp"

namespace tandem::app {

namespace {

volatile sig_atomic_t g_view_stop = 0;
void on_view_signal(int sig) { g_view_stop = sig; }

struct ViewArgs {
  std::string file;
  std::optional<std::string> dds;
  uint32_t domain = 0;
  std::string mode = "lockstep";
  std::string bind = "127.0.0.1";
  uint16_t port = 8765;
  std::vector<std::string> topics;
  double max_rate_hz = 60.0;
  double scene_rate_hz = 30.0;
  std::size_t queue_bytes = 8u << 20;
  std::optional<std::string> secure_dir;
  std::string identity = "tandem-recorder";
  std::optional<double> duration_s;
  double rate = 1.0;
  bool loop = false;
  double start_delay_s = 1.0;
  std::optional<std::string> page_dir;
  std::optional<std::string> qos_path;
  bool allow_publish = false;
};

/// [samples per instance] How deep the view's readers run (see view_live).
constexpr int32_t kViewDepth = 100;

/// What the view needs of one sample besides its bytes.
struct Decoded {
  uint64_t stream = 0;  // instance key (both keys of an obstacle track)
  int64_t step = -1;    // header.step; -1 without a FrameHeader
  int64_t stamp_ns = 0;
  bool run_start = false;  // a RunConfig: a run publishes it once, as it starts
};

/// One channel of the view: a tandem topic (or a file's channel) with its decoder.
struct ViewChannel {
  view::Channel channel;
  std::function<Decoded(const uint8_t*, std::size_t, view::SceneBuilder&, view::LiveStatus&)> decode;  // throws xcdr1::DecodeError
};

/// The decoder of `type_name`: keys and step for decimation and log time; the scene's inputs.
std::function<Decoded(const uint8_t*, std::size_t, view::SceneBuilder&, view::LiveStatus&)> decoder_for(const std::string& type_name) {
  std::function<Decoded(const uint8_t*, std::size_t, view::SceneBuilder&, view::LiveStatus&)> f;
  transport::with_topic_type(type_name, [&](auto tag) {
    using T = typename decltype(tag)::type;
    f = [](const uint8_t* d, std::size_t n, view::SceneBuilder& scene, view::LiveStatus& live) {
      T m;
      transport::xcdr1::decode(d, n, m);
      Decoded out;
      out.stream = runtime::message_key(m);
      if constexpr (requires { m.track_id; }) out.stream = (out.stream << 32) | m.track_id;
      if constexpr (runtime::FramedMessage<T>) {
        out.step = static_cast<int64_t>(m.header.step);
        out.stamp_ns = m.header.stamp_ns;
      } else if constexpr (requires { m.stamp_ns; }) {
        out.stamp_ns = m.stamp_ns;
      }
      if constexpr (std::is_same_v<T, msg::VehicleState>) scene.on_vehicle(m);
      if constexpr (std::is_same_v<T, msg::PayloadState>) scene.on_payload(m);
      if constexpr (std::is_same_v<T, msg::CableShape>) scene.on_cable(m);
      if constexpr (std::is_same_v<T, msg::Reference>) {
        scene.on_reference(m);
        live.on_reference(m);
      }
      if constexpr (std::is_same_v<T, msg::FormationTelemetry>) live.on_telemetry(m);
      if constexpr (std::is_same_v<T, msg::Progress>) live.on_progress(m);
      if constexpr (std::is_same_v<T, msg::ObstacleTrackSet>) scene.on_tracks(m);
      if constexpr (std::is_same_v<T, msg::WindField>) scene.on_wind(m);
      if constexpr (std::is_same_v<T, msg::RunConfig>) {
        out.run_start = true;
        live.on_run_config(m);
        try {
          scene.set_config(nlohmann::json::parse(m.config_json));
        } catch (const std::exception&) {  // a scene without buildings; the channel carries the sample all the same
        }
      }
      return out;
    };
  });
  return f;
}

/// Decimation, the scene and the time messages over the channels, for live and file views.
class Feed {
 public:
  /// `frame_time`: the log time of a sample is its frame's simulated time (header.step x 1 ms;
  /// ObstacleTrack: stamp_ns), as the recorder's in lock-step runs, and time messages carry it;
  /// otherwise the time the caller gives (reception time, or the file's log time).
  Feed(view::WsServer& server, std::vector<ViewChannel> channels, const ViewArgs& a, bool frame_time, bool send_time)
      : server_(server), channels_(std::move(channels)), decimator_(a.max_rate_hz), scene_rate_(a.scene_rate_hz),
        frame_time_(frame_time), send_time_(send_time) {
    scene_id_ = 0;
    for (const auto& c : channels_) scene_id_ = std::max(scene_id_, c.channel.id);
    ++scene_id_;
    std::vector<view::Channel> ads;
    for (const auto& c : channels_) ads.push_back(c.channel);
    ads.push_back({scene_id_, "tandem/scene", "json", "foxglove.SceneUpdate", view::SceneBuilder::json_schema(), "jsonschema"});
    ads.push_back({scene_id_ + 1, "tandem/live", "json", "tandem.LiveStatus", view::LiveStatus::json_schema(), "jsonschema"});
    server_.add_channels(ads);
  }
  const std::vector<ViewChannel>& channels() const { return channels_; }

  /// One message of channels()[i]; `given_ns`: its reception time (live) or log time (file).
  void on_message(std::size_t i, const uint8_t* data, std::size_t size, uint64_t given_ns) {
    const ViewChannel& c = channels_[i];
    Decoded d;
    if (c.decode) {
      try {
        d = c.decode(data, size, scene_, live_);
      } catch (const transport::xcdr1::DecodeError&) {
        ++invalid_;  // passed on all the same: the view shows what was on the wire
      }
    }
    uint64_t log_time_ns = given_ns;
    if (frame_time_)
      log_time_ns = d.step >= 0 ? static_cast<uint64_t>(d.step) * 1'000'000u : static_cast<uint64_t>(std::max<int64_t>(d.stamp_ns, 0));
    if (decimator_.keep((static_cast<uint64_t>(c.channel.id) << 48) ^ d.stream, log_time_ns)) {
      server_.publish(c.channel.id, log_time_ns, data, size);
      ++published_;
    }
    // A second RunConfig is a new run on the domain (a run publishes it once, before its first
    // step; successive runs of one configuration share their run id; the first one seen may
    // come late, transient-local, during its run): the clock of the time messages and the scene
    // start anew. A log time that goes back says nothing by itself: the readers of different
    // topics lag differently.
    if (d.run_start) {
      if (seen_run_config_ && started_) restart(log_time_ns);
      seen_run_config_ = true;
    }
    if (c.channel.topic == kVehicleStateTopic && d.step >= 0) on_vehicle_time(log_time_ns);
    if (log_time_ns > now_ns_ || !started_) {
      now_ns_ = log_time_ns;
      if (send_time_ && time_decimator_.keep(0, now_ns_)) server_.publish_time(now_ns_);
      if (live_decimator_.keep(0, now_ns_) && server_.subscribed(scene_id_ + 1)) {
        const std::string s = live_.json_text(now_ns_);
        server_.publish(scene_id_ + 1, now_ns_, reinterpret_cast<const uint8_t*>(s.data()), s.size());
      }
    }
    started_ = true;
  }
  /// The clock starts anew at `t_ns` (a new run; a recording played again).
  void restart(uint64_t t_ns) {
    now_ns_ = t_ns;
    started_ = false;
    vehicle_time_ns_ = 0;
    scene_.clear_path();
  }
  uint64_t published() const { return published_; }
  uint64_t invalid() const { return invalid_; }
  uint64_t scenes() const { return scenes_; }

 private:
  static constexpr const char* kVehicleStateTopic = "tandem/vehicle_state";

  /// The scene is a snapshot of the physics: its clock is the vehicles' time, the newest of their
  /// states (each vehicle shown at its latest state, at or before it), never the newest sample
  /// of any topic (in lock-step the mission and the controller may run ahead of the vehicles by
  /// the flow-control window, so a scene stamped with their time would show the vehicles of an
  /// earlier step than its stamp says).
  void on_vehicle_time(uint64_t t_ns) {
    vehicle_time_ns_ = std::max(vehicle_time_ns_, t_ns);
    if (!scene_decimator_.keep(0, vehicle_time_ns_) || !server_.subscribed(scene_id_)) return;
    const bool with_static = scenes_ % std::max<uint64_t>(1, static_cast<uint64_t>(scene_rate_)) == 0;
    const std::string s = scene_.update_json(vehicle_time_ns_, with_static);
    server_.publish(scene_id_, vehicle_time_ns_, reinterpret_cast<const uint8_t*>(s.data()), s.size());
    ++scenes_;
  }

  view::WsServer& server_;
  std::vector<ViewChannel> channels_;
  view::Decimator decimator_;
  view::Decimator time_decimator_{60.0};
  double scene_rate_;
  view::Decimator scene_decimator_{scene_rate_};
  view::SceneBuilder scene_;
  view::LiveStatus live_;
  view::Decimator live_decimator_{10.0};  // the page's plots and status line: 10 per second of log time
  bool frame_time_, send_time_;
  uint32_t scene_id_ = 0;
  uint64_t now_ns_ = 0, published_ = 0, invalid_ = 0, scenes_ = 0;
  uint64_t vehicle_time_ns_ = 0;  // the log time of the newest vehicle state
  bool started_ = false;
  bool seen_run_config_ = false;
};

std::string page_dir(const ViewArgs& a) {
  if (a.page_dir) return *a.page_dir;
  const std::filesystem::path p = data_dir().report.parent_path() / "view" / "page";
  return std::filesystem::is_regular_file(p / "index.html") ? p.string() : std::string();
}

std::unique_ptr<view::WsServer> make_server(const ViewArgs& a, bool time_capability, const std::string& source) {
  view::ServerOptions o;
  // Client advertises: obstacle tracks with --allow-publish (live only), nothing else ever.
  o.accept_client_topic = [allow = a.allow_publish](const view::ClientChannel& c) {
    return view::client_channel_refusal(c, allow);
  };
  if (a.allow_publish) {
    o.info.capabilities.push_back("clientPublish");
    o.info.supported_encodings = {"json"};
  }
  o.bind = a.bind;
  o.port = a.port;
  o.client_queue_bytes = a.queue_bytes;
  o.page_dir = page_dir(a);
  o.info.name = "tandem view";
  if (time_capability) o.info.capabilities.push_back("time");
  o.info.metadata = {{"source", source}, {"frame", "world: ENU (x east, y north, z up); tandem's W is NWU"}};
  o.info.session_id = std::to_string(recorder::real_now_ns());
  if (a.bind != "127.0.0.1" && a.bind != "::1" && a.bind.rfind("127.", 0) != 0)
    std::cerr << "view: WARNING: serving on " << a.bind << ":" << a.port
              << ": anyone who reaches this address can watch the run (no authentication)\n";
  auto s = std::make_unique<view::WsServer>(o);
  std::cerr << "view: serving foxglove.websocket.v1 on ws://" << a.bind << ":" << s->port()
            << (o.page_dir.empty() ? std::string() : "  and the live page on http://" + a.bind + ":" + std::to_string(s->port()) + "/")
            << "\n";
  return s;
}

void install_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_view_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGHUP, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);
}

std::chrono::steady_clock::time_point deadline(const ViewArgs& a) {
  return a.duration_s ? std::chrono::steady_clock::now() +
                            std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(*a.duration_s))
                      : std::chrono::steady_clock::time_point::max();
}

int view_live(const ViewArgs& a) {
  const transport::Vendor vendor = resolve_vendor("default", a.dds, "tandem view --dds");
  const transport::RunMode mode = *transport::parse_run_mode(a.mode);
  const transport::QosProfiles profiles = transport::load_qos_or_default(a.qos_path);
  const transport::TopicTable& table = transport::default_topic_table();
  std::vector<const transport::TopicInfo*> chosen;
  if (a.topics.empty())
    for (const auto& t : table.topics()) chosen.push_back(&t);
  else
    for (const auto& name : a.topics) chosen.push_back(&table.at(name));  // throws naming the known topics

  transport::ParticipantOptions po;
  po.vendor = vendor;
  po.domain_id = a.domain;
  po.name = "tandem-view";
  if (a.secure_dir) {
    po.security = tool_security(*a.secure_dir, a.identity, vendor);
    po.name = a.identity;  // the identity's CN
  }
  auto participant = transport::make_participant(po);
  std::vector<ViewChannel> channels;
  std::vector<std::unique_ptr<transport::ErasedReader>> readers;
  uint32_t id = 1;
  for (const transport::TopicInfo* info : chosen) {
    ViewChannel c;
    c.channel = {id++, info->name, "cdr", info->type_name, std::string(recorder::schema_text(info->type_name)), "omgidl"};
    c.decode = decoder_for(info->type_name);
    transport::TypeOps ops;
    transport::with_topic_type(info->type_name, [&](auto tag) { ops = transport::TypeOps::of<typename decltype(tag)::type>(); });
    // The recorder's readers (no lifespan, every partition of the topic), but only 100 samples
    // deep per instance, not the recorder's 1,000-4,096: a viewer that falls behind on a loaded
    // machine should lose old samples, not show the run seconds late (100 ms of a 1 kHz stream).
    transport::QosProfile q = transport::recording_reader_qos(table.qos(info->name, mode, profiles), kViewDepth);
    q.partitions = info->reader_partitions();
    readers.push_back(participant->create_reader_erased(info->spec(), ops, q));
    channels.push_back(std::move(c));
  }
  install_signals();
  // Client tracks go out as `tandem inject` writes them: tandem/obstacle_track, the async QoS.
  transport::Writer<msg::ObstacleTrack> track_writer;
  if (a.allow_publish)
    track_writer = participant->create_writer<msg::ObstacleTrack>(
        view::kClientTrackTopic, table.qos(view::kClientTrackTopic, transport::RunMode::Async, profiles));
  view::ClientTrackCounts client_tracks;
  std::map<uint64_t, uint64_t> client_messages;  // per client: messages so far (to name one in errors)
  auto take_client_tracks = [&](view::WsServer& server) {
    for (const view::ClientMessageIn& m : server.take_client_messages()) {
      const std::string where = "client " + std::to_string(m.client) + " message " + std::to_string(++client_messages[m.client]) +
                                " on " + m.channel.topic;
      const view::ClientTrackResult r = view::client_track(m.payload, where, m.client, transport::realtime_ns());
      client_tracks.count(r);
      if (r.track)
        track_writer.write(*r.track);
      else
        server.status_to(m.client, view::StatusLevel::Error, r.error);
    }
  };
  auto server = make_server(a, mode == transport::RunMode::Lockstep,
                            std::string(transport::to_string(vendor)) + " domain " + std::to_string(a.domain));
  if (a.allow_publish)
    std::cerr << "view: client publishing on: clients may publish " << view::kClientTrackTopic << " (JSON) only\n";
  const bool lockstep = mode == transport::RunMode::Lockstep;
  Feed feed(*server, std::move(channels), a, lockstep, lockstep);
  const auto until = deadline(a);
  while (!g_view_stop && std::chrono::steady_clock::now() < until) {
    const uint64_t gen = participant->notifier().generation();
    for (std::size_t i = 0; i < readers.size(); ++i)
      readers[i]->take_raw(
          [&](const transport::RawSample& raw) {
            feed.on_message(i, raw.data, raw.size, static_cast<uint64_t>(std::max<int64_t>(raw.reception_timestamp_ns, 0)));
          },
          SIZE_MAX);
    if (a.allow_publish) take_client_tracks(*server);
    participant->notifier().wait_for(gen, std::chrono::milliseconds(a.allow_publish ? 20 : 100));
  }
  const view::ServerStats st = server->stats();
  std::cerr << "view: " << feed.published() << " messages published, " << feed.scenes() << " scenes, " << st.clients_total
            << " clients, " << st.data_dropped << " data frames dropped for slow clients, " << feed.invalid()
            << " undecodable samples\n";
  if (a.allow_publish) std::cerr << "view: client tracks: " << client_tracks.text() << "\n";
  return 0;
}

int view_file(const ViewArgs& a) {
  const recorder::McapReader r = recorder::McapReader::open(a.file, /*allow_truncated=*/true);
  std::vector<ViewChannel> channels;
  std::map<uint16_t, std::size_t> index;  // file channel id -> channels[]
  for (const auto& [id, c] : r.channels()) {
    if (!a.topics.empty() && std::find(a.topics.begin(), a.topics.end(), c.topic) == a.topics.end()) continue;
    const auto s = r.schemas().find(c.schema_id);
    ViewChannel vc;
    vc.channel = {id, c.topic, c.message_encoding, s == r.schemas().end() ? std::string() : s->second.name,
                  s == r.schemas().end() ? std::string() : s->second.data,
                  s == r.schemas().end() ? std::string() : s->second.encoding};
    if (c.message_encoding == "cdr" && s != r.schemas().end()) vc.decode = decoder_for(s->second.name);
    index[id] = channels.size();
    channels.push_back(std::move(vc));
  }
  struct Msg {
    std::size_t channel;
    uint64_t log_time;
    std::vector<uint8_t> data;
  };
  std::vector<Msg> msgs;  // file order
  r.for_each_message([&](const recorder::MessageView& m) {
    const auto it = index.find(m.channel_id);
    if (it != index.end()) msgs.push_back({it->second, m.log_time, std::vector<uint8_t>(m.data, m.data + m.size)});
  });
  std::cerr << "view: " << a.file << ": " << msgs.size() << " messages on " << channels.size() << " channels\n";
  install_signals();
  auto server = make_server(a, true, a.file);
  Feed feed(*server, std::move(channels), a, /*frame_time=*/false, /*send_time=*/true);
  const auto until = deadline(a);
  auto wait_until = [&](std::chrono::steady_clock::time_point t) {
    while (!g_view_stop && std::chrono::steady_clock::now() < t && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(t - std::chrono::steady_clock::now(),
                                                                                 std::chrono::milliseconds(50)));
  };
  // The pace starts once a client is there (and --start-delay-s later, for its subscriptions).
  while (!g_view_stop && server->clients() == 0 && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  wait_until(std::chrono::steady_clock::now() +
             std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(a.start_delay_s)));
  bool again = false;
  do {
    if (again) feed.restart(msgs.empty() ? 0 : msgs.front().log_time);
    again = true;
    const auto t0 = std::chrono::steady_clock::now();
    const uint64_t first = msgs.empty() ? 0 : msgs.front().log_time;
    uint64_t paced = first;  // log times in file order may step back a little (several writers): the pace never does
    for (const Msg& m : msgs) {
      if (g_view_stop || std::chrono::steady_clock::now() >= until) break;
      paced = std::max(paced, m.log_time);
      wait_until(t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                          std::chrono::duration<double>(static_cast<double>(paced - first) * 1e-9 / a.rate)));
      feed.on_message(m.channel, m.data.data(), m.data.size(), m.log_time);
    }
  } while (a.loop && !g_view_stop && std::chrono::steady_clock::now() < until);
  // Let the clients take what is queued (at most 10 s), then close.
  const auto flush_until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!g_view_stop && !server->drained() && std::chrono::steady_clock::now() < flush_until)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const view::ServerStats st = server->stats();
  std::cerr << "view: " << feed.published() << " messages published, " << feed.scenes() << " scenes, " << st.clients_total
            << " clients, " << st.data_dropped << " data frames dropped for slow clients\n";
  return 0;
}

}  // namespace

ViewChild::ViewChild(const RunArgs& a, const std::string& port) {
  const Deployment d = load_deployment(a.deploy_path);
  if (d.processes.empty()) throw std::runtime_error("--view: " + a.deploy_path + " has no process");
  const transport::Vendor vendor = resolve_vendor(d.processes.front().vendor, a.dds, "--view");
  if (vendor == transport::Vendor{})
    throw std::runtime_error("--view needs a DDS vendor (--dds cyclonedds or fastdds): an in-process run has no domain to watch");
  std::vector<std::string> argv{self_exe_path(), "view", "--dds", transport::to_string(vendor), "--domain",
                                std::to_string(a.domain.value_or(d.domain_id)), "--mode", transport::to_string(a.mode),
                                "--port", port};
  if (a.secure_dir) argv.insert(argv.end(), {"--secure", *a.secure_dir});
  pid_ = spawn_child(argv, std::nullopt, "view");
  if (pid_ < 0) throw std::runtime_error("--view: cannot start tandem view");
}

ViewChild::~ViewChild() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGTERM);
  int status = 0;
  ::waitpid(pid_, &status, 0);
}

Verb add_view_verb(CLI::App& app) {
  auto a = std::make_shared<ViewArgs>();
  auto* cmd = app.add_subcommand("view", "serve a live run (--dds, --domain) or a recording (FILE.mcap) to Foxglove, Lichtblick "
                                         "and the live page over the Foxglove WebSocket protocol (docs/live-view.md)");
  cmd->add_option("FILE", a->file, "a recording to serve instead of a live domain")->check(CLI::ExistingFile);
  cmd->add_option("--dds", a->dds, "live: fastdds or cyclonedds (default: $TANDEM_DDS, else cyclonedds)")
      ->check(CLI::IsMember({"fastdds", "cyclonedds", "local"}));
  cmd->add_option("--domain", a->domain, "live: DDS domain id")->check(CLI::Range(0, 232));
  cmd->add_option("--mode", a->mode, "live: lockstep (log time = simulated time, and time messages) or async (reception time)")
      ->check(CLI::IsMember({"lockstep", "async"}));
  cmd->add_option("--bind", a->bind, "address to listen on (default 127.0.0.1; any other prints a warning)");
  cmd->add_option("--port", a->port, "TCP port of the WebSocket server and the page (0: any free port)");
  cmd->add_option("--topics", a->topics, "serve only these topics (default: all of idl/topics.json, or all of the file)")->delimiter(',');
  cmd->add_option("--max-rate-hz", a->max_rate_hz, "at most this many messages per second of log time per channel and "
                                                   "instance (0: every message)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--scene-rate-hz", a->scene_rate_hz, "foxglove.SceneUpdate messages per second of log time")->check(CLI::PositiveNumber);
  cmd->add_option("--queue-bytes", a->queue_bytes, "[bytes] per client: beyond this the oldest data is dropped");
  cmd->add_option("--secure", a->secure_dir, "live: DDS Security: join a secured run with --identity of this `tandem security init` directory");
  cmd->add_option("--identity", a->identity, "the identity of --secure (default tandem-recorder: reads every topic, writes none)");
  cmd->add_option("--duration-s", a->duration_s, "stop after this many wall-clock seconds")->check(CLI::PositiveNumber);
  cmd->add_option("--rate", a->rate, "file: pace factor (2 = twice the recorded pace)")->check(CLI::PositiveNumber);
  cmd->add_flag("--loop", a->loop, "file: start again at the end");
  cmd->add_option("--start-delay-s", a->start_delay_s, "file: wait this long after the first client connects")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--page-dir", a->page_dir, "the live page's files (default: the shipped page)")->check(CLI::ExistingDirectory);
  cmd->add_flag("--allow-publish", a->allow_publish,
                "live: clients may publish obstacle tracks (tandem/obstacle_track, JSON; checked like every outside "
                "track) and nothing else");
  cmd->add_option("--qos", a->qos_path, "QoS profile file (default: the embedded qos/profiles.xml)")->check(CLI::ExistingFile);
  return {cmd, [a] {
            try {
              if (!a->file.empty()) {
                if (a->dds || a->secure_dir) throw std::runtime_error("FILE and --dds/--secure exclude each other");
                if (a->allow_publish) throw std::runtime_error("--allow-publish is for live runs: a recording takes no tracks");
                return view_file(*a);
              }
              return view_live(*a);
            } catch (const std::exception& e) {
              std::cerr << "view: error: " << e.what() << "\n";
              return 1;
            }
          }};
}

}  // namespace tandem::app
