#include "run_host.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "async_counts.hpp"
#include "child_process.hpp"
#include "deployment.hpp"
#include "monitor.hpp"
#include "progress_display.hpp"
#include "security_plan.hpp"
#include "tandem/scenario/scenario.hpp"
#include "tandem/common/json_reader.hpp"
#include "tandem/runtime/digest.hpp"
#include "tandem/recorder/raw_recorder.hpp"
#include "tandem/recorder/recorder_component.hpp"
#include "tandem/runtime/executor.hpp"
#include "tandem/transport/net_address.hpp"
#include "tandem/transport/qos_loader.hpp"

namespace tandem::app {

using scenario::load_scenario;
using scenario::Scenario;
using shells::Monitor;

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

std::string run_name(const RunArgs& a, const Scenario& s, const Deployment& d) {
  return a.name ? *a.name : s.name + "-" + d.name;
}

int64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

/// The run id every process of one run shares, unless one is given: tandem/* samples of other
/// runs on the domain are ignored by it. Derived from the configuration alone, so that
/// processes started separately (by hand, or by the launchers of several hosts) agree.
uint64_t config_run_id(const Scenario& s, uint32_t domain) { return s.config_hash ^ static_cast<uint64_t>(domain); }

/// A process placed on a host must run on that host: its participants are pinned to the host's
/// interface address, which must therefore be one of this machine's.
void check_host_is_here(const Deployment& d, const std::string& host) {
  const HostSpec& h = d.host(host);
  if (!transport::is_local_ipv4(h.interface_address))
    throw config::ConfigError(d.file + ": host '" + h.name + "' has interface " + h.interface_address +
                              ", which is not an address of this machine (is this host '" + h.name + "'?)");
}

/// Every process checks that it runs the same configuration as the owner: a process started
/// with another scenario file, overrides or duration must not join (it would diverge silently).
/// The owner's writer is returned: it must live as long as the run, so that processes that
/// join later still get the transient-local RunConfig.
transport::Writer<msg::RunConfig> exchange_run_config(transport::Participant& participant, const runtime::QosResolver& qos, const Scenario& s,
                         const Deployment& d, bool owner, uint64_t run_id, transport::RunMode mode,
                         std::chrono::milliseconds timeout) {
  const std::string topic = "tandem/run_config";
  auto reader = participant.create_reader<msg::RunConfig>(topic, qos(topic));
  transport::Writer<msg::RunConfig> writer;
  if (owner) {
    writer = participant.create_writer<msg::RunConfig>(topic, qos(topic));
    msg::RunConfig rc;
    rc.header.run_id = run_id;
    rc.scenario = s.name.substr(0, 64);
    rc.mode = transport::to_string(mode);
    rc.config_hash = s.config_hash;
    for (const auto& m : d.roster()) rc.roster.push_back({m.component_id, m.name.substr(0, 64), m.kind.substr(0, 64)});
    rc.config_json = s.effective.dump();
    writer.write(rc);
  }
  const auto t0 = Clock::now();
  std::optional<msg::RunConfig> other_run;  // the last RunConfig of another run: named on timeout
  for (;;) {
    const uint64_t gen = participant.notifier().generation();
    for (const auto& rc : reader.take()) {
      if (rc.header.run_id != run_id) {
        other_run = rc;
        continue;
      }
      if (rc.config_hash != s.config_hash) {
        throw runtime::RunError("configuration mismatch: RunConfig of run " + std::to_string(run_id) + " has hash " +
                                std::to_string(rc.config_hash) + ", this process loaded " + s.file + " with hash " +
                                std::to_string(s.config_hash));
      }
      if (rc.mode != transport::to_string(mode)) {
        throw runtime::RunError("configuration mismatch: the run is " + rc.mode + ", this process was started " +
                                transport::to_string(mode));
      }
      return writer;
    }
    if (Clock::now() - t0 > timeout) {
      std::string hint = "is the owner process running?";
      // Across hosts, a launcher given another scenario, overrides, duration or --run-id than
      // the owner's derives another run id: say so rather than only that nothing came.
      if (other_run)
        hint = "the domain carries run " + std::to_string(other_run->header.run_id) + " (scenario " + other_run->scenario +
               ", config hash " + std::to_string(other_run->config_hash) + ", this process has " +
               std::to_string(s.config_hash) + "): every host must be started with the same scenario, --set, "
               "--duration-s and --run-id";
      throw runtime::RunError("start: no RunConfig for run " + std::to_string(run_id) + " within " +
                              std::to_string(timeout.count() / 1000) + " s (" + hint + ")");
    }
    participant.notifier().wait_for(gen, std::chrono::milliseconds(50));
  }
}

/// What the producers of this process wrote, per topic and key (for the recorder's check).
recorder::TopicKeyCounts written_counts(const runtime::Executor& exec, const Deployment& deploy, const ProcessSpec& proc) {
  recorder::TopicKeyCounts c;
  const auto& table = transport::default_topic_table();
  for (const auto& cname : proc.components) {
    const runtime::PortSet* ports = exec.ports(deploy.component(cname).component_id);
    if (!ports) continue;
    for (const auto& out : ports->outputs()) {
      const transport::TopicInfo* info = table.find(out->topic);
      for (const auto& [key, n] : out->written) c[{out->topic, recorder::key_text(info && info->keyed(), key)}] += n;
    }
  }
  return c;
}

/// The recording's counts against the producers' (topics: those the recorder records); prints
/// each difference and returns the exit code it asks for. Lock-step: the flow-control window
/// holds every writer for the recorder, so the file must hold every sample, and a difference
/// fails the run (2). Async: nothing holds a writer for the recorder, and the streams are
/// volatile and mostly best effort, so what was sent before its readers matched, or lost on the
/// way, is missing: the differences and the share recorded are reported, and the run stands (0).
int check_recording_counts(const recorder::TopicKeyCounts& written, const recorder::TopicKeyCounts& recorded,
                           const std::vector<std::string>& topics, transport::RunMode mode, const std::string& pfx) {
  const std::vector<std::string> diffs = recorder::compare_counts(written, recorded, topics);
  if (diffs.empty()) {
    std::cerr << pfx << "recording complete: every producer's count per topic and key recorded\n";
    return 0;
  }
  if (mode == transport::RunMode::Lockstep) {
    for (const auto& d : diffs) std::cerr << pfx << "RECORDING INCOMPLETE: " << d << "\n";
    return 2;
  }
  const recorder::CountTotals t = recorder::count_totals(written, recorded, topics);
  for (const auto& d : diffs) std::cerr << pfx << "async recording: " << d << "\n";
  std::cerr << pfx << "async recording: " << t.recorded_of_written << " of the " << t.written
            << " samples the producers wrote ("
            << (t.written ? 100.0 * static_cast<double>(t.recorded_of_written) / static_cast<double>(t.written) : 100.0)
            << " %); an async run does not hold its writers for the recorder\n";
  return 0;
}

/// Live tracks are async-only by design: a lock-step run takes outside tracks only from a track
/// file played at its steps (a track_player: `tandem inject --lockstep FILE`), because a live
/// sample has no step, and reading it would make the run's digests depend on when it arrived.
/// The controller's process of a lock-step run reads the live single updates
/// (tandem/obstacle_track, which only outside sources write) once the run has ended, never to
/// use them, so that the run says it ignored them instead of dropping them silently. The
/// topic's QoS keeps the latest update of every (source, track) and is transient-local, so the
/// tracks of the whole run are still there at the end.
class IgnoredLiveTracks {
 public:
  IgnoredLiveTracks(transport::Participant& participant, const transport::QosProfiles& profiles)
      : reader_(participant.create_reader<msg::ObstacleTrack>(
            "tandem/obstacle_track",
            transport::default_topic_table().qos("tandem/obstacle_track", transport::RunMode::Async, profiles))) {}
  /// What was ignored; empty when no live track came.
  std::string finish() {
    std::set<std::pair<uint32_t, uint32_t>> tracks;
    std::set<uint32_t> sources;
    reader_.take_each([&](const msg::ObstacleTrack& t) {
      tracks.insert({t.source_id, t.track_id});
      sources.insert(t.source_id);
    });
    if (tracks.empty()) return {};
    std::string ids;
    for (uint32_t id : sources) ids += (ids.empty() ? "" : ", ") + std::to_string(id);
    return "ignored " + std::to_string(tracks.size()) + " live tracks on tandem/obstacle_track (sources " + ids +
           "): a lock-step run does not read live tracks (they would make it irreproducible); play them from a "
           "file at the run's steps with `tandem inject --lockstep FILE`, or run async";
  }

 private:
  transport::Reader<msg::ObstacleTrack> reader_;
};

fs::path recording_file(const RunArgs& a, const fs::path& run_dir) {
  return a.record->empty() ? run_dir / "run.mcap" : fs::path(*a.record);
}

}  // namespace

void add_recorder(Deployment& d, const std::string& file) {
  ComponentSpec c;
  c.component_id = static_cast<uint32_t>(d.components.size() + 1);
  c.name = "recorder";
  c.kind = "recorder";
  if (!file.empty()) c.settings["file"] = file;
  for (const auto& existing : d.components)
    if (existing.name == c.name) throw config::ConfigError(d.file + ": already has a component named 'recorder'");
  d.components.push_back(c);
  if (d.processes.size() == 1) {
    d.processes.front().components.push_back(c.name);
  } else {
    ProcessSpec p;
    p.name = "recorder";
    p.vendor = "default";
    p.components = {c.name};
    d.processes.push_back(p);
  }
}

int run_here(const RunArgs& a) {
  const std::string& pfx = a.log_prefix;
  try {
    Scenario scenario = load_scenario(a.scenario_path, a.overrides, a.duration_s);
    Deployment deploy = load_deployment(a.deploy_path);
    if (a.record) add_recorder(deploy, *a.record);
    const ProcessSpec* proc = nullptr;
    if (a.process) {
      proc = &deploy.process(*a.process);
    } else if (deploy.processes.size() == 1) {
      proc = &deploy.processes.front();
    } else {
      throw config::ConfigError(deploy.file + ": has " + std::to_string(deploy.processes.size()) +
                                 " processes: name one with --process, or start them all with tandem launch");
    }
    const std::string vendor_name = (proc->vendor == "default" && a.dds) ? *a.dds : proc->vendor;
    const transport::Vendor vendor = resolve_vendor(vendor_name, deploy.file + ": process " + proc->name);
    const uint32_t domain = a.domain.value_or(deploy.domain_id);
    const transport::QosProfiles qos_profiles = transport::load_qos_or_default(a.qos_path);
    const transport::TopicTable& topics = transport::default_topic_table();
    topics.check_profiles(qos_profiles);
    const transport::RunMode mode = a.mode;
    runtime::QosResolver qos = [&topics, &qos_profiles, mode](const std::string& topic) {
      return topics.qos(topic, mode, qos_profiles);
    };

    const std::string name = run_name(a, scenario, deploy);
    const fs::path run_dir = fs::path(a.runs_dir) / name;
    fs::create_directories(run_dir);
    const bool owner = &deploy.run_owner() == proc;
    if (owner) {
      std::ofstream(run_dir / "effective-config.json") << scenario.effective.dump(2) << "\n";
    }
    const uint64_t run_id = a.run_id.value_or(config_run_id(scenario, domain));
    if (!proc->host.empty()) check_host_is_here(deploy, proc->host);
    const auto hosts_kind = [&](const std::string& kind) {
      return std::any_of(proc->components.begin(), proc->components.end(),
                         [&](const std::string& c) { return deploy.component(c).kind == kind; });
    };
    // Said once per run: by the process that hosts the cable.
    if (mode == transport::RunMode::Async && hosts_kind("cable")) {
      const std::string w = async_hook_coupling_warning(deploy);
      if (!w.empty()) std::cerr << pfx << "warning: " << w << "\n";
    }

    transport::ParticipantOptions popts;
    popts.vendor = vendor;
    popts.domain_id = domain;
    popts.name = "tandem-" + proc->name;
    if (proc->network) popts.network = *proc->network;
    if (a.secure_dir) popts.security = process_security(*a.secure_dir, deploy, *proc, vendor);
    auto participant = transport::make_participant(popts);

    runtime::RunOptions ro;
    ro.mode = mode;
    ro.steps = scenario.steps;
    ro.run_id = run_id;
    ro.window_steps = scenario.window_steps;
    ro.progress_every_steps = scenario.progress_every_steps;
    ro.realtime_factor = a.realtime_factor;

    auto run_config_writer = exchange_run_config(*participant, qos, scenario, deploy, owner, run_id, mode, ro.start_timeout);

    std::map<uint32_t, std::ofstream> digest_files;
    if (a.digests && mode == transport::RunMode::Lockstep) {
      fs::create_directories(run_dir / "digests");
      for (const auto& cname : proc->components) {
        const auto& c = deploy.component(cname);
        digest_files[c.component_id].open(run_dir / "digests" / (c.name + ".u64"), std::ios::binary | std::ios::trunc);
      }
      ro.on_digest = [&digest_files](uint32_t id, runtime::Step, uint64_t digest) {
        digest_files[id].write(reinterpret_cast<const char*>(&digest), sizeof digest);
      };
    }
    ProgressDisplay display(pfx + scenario.name, a.progress);
    ro.on_progress = [&display](runtime::Step done, uint64_t total, double wall_s) { display.update(done, total, wall_s); };
    std::optional<IgnoredLiveTracks> ignored_live_tracks;
    if (mode == transport::RunMode::Lockstep && hosts_kind("controller")) ignored_live_tracks.emplace(*participant, qos_profiles);

    runtime::Executor exec(*participant, qos, deploy.roster(), ro);
    Monitor* monitor = nullptr;
    for (const auto& cname : proc->components) {
      const auto& c = deploy.component(cname);
      runtime::ComponentContext ctx;
      ctx.name = c.name;
      ctx.kind = c.kind;
      ctx.component_id = c.component_id;
      ctx.scenario = scenario.effective;
      ctx.settings = c.settings;
      ctx.settings["run_dir"] = run_dir.string();
      if (c.kind == "track_player" && a.track_file) ctx.settings["file"] = *a.track_file;
      if (c.kind == "recorder") {
        if (a.record) ctx.settings["file"] = recording_file(a, run_dir).string();
        ctx.settings["recording"] = {{"vendor", transport::to_string(vendor)},
                                     {"domain_id", domain},
                                     {"deployment", deploy.name},
                                     {"deployment_file", deploy.file},
                                     {"process", proc->name},
                                     {"scenario", scenario.name},
                                     {"scenario_file", scenario.file},
                                     {"run_id", std::to_string(run_id)},
                                     {"session_id", std::to_string(run_id)},
                                     {"dds_version", transport::vendor_version(vendor)}};
        const std::string qos_text = a.qos_path ? [&] {
          std::ifstream f(*a.qos_path);
          return std::string(std::istreambuf_iterator<char>(f), {});
        }() : std::string(transport::embedded_qos_xml());
        ctx.settings["qos_file"] = a.qos_path.value_or("qos/profiles.xml (embedded)");
        ctx.settings["qos_hash"] = std::to_string(runtime::hash64(qos_text));
      }
      ctx.roster = deploy.roster();
      ctx.mode = mode;
      ctx.seed = runtime::Digest().u64(scenario.seed).u64(c.component_id).value();
      auto comp = runtime::ComponentRegistry::instance().make(ctx);
      if (auto* m = dynamic_cast<Monitor*>(comp.get())) monitor = m;
      exec.add({c.component_id, c.name, c.kind}, std::move(comp));
    }

    const runtime::RunResult result = exec.run();
    display.finish();
    if (ignored_live_tracks)
      if (const std::string w = ignored_live_tracks->finish(); !w.empty()) std::cerr << pfx << "warning: " << w << "\n";
    if (mode == transport::RunMode::Async) {
      auto name_of = [&deploy](uint32_t id) {
        for (const auto& m : deploy.roster())
          if (m.component_id == id) return m.name;
        return std::to_string(id);
      };
      for (const auto& [id, held] : result.startup.held_s)
        std::cerr << pfx << "start-up: " << name_of(id) << " held its initial state for " << held
                  << " s until its inputs arrived\n";
      if (result.startup.all_running_after_s)
        std::cerr << pfx << "start-up: every member running after " << *result.startup.all_running_after_s << " s\n";
      for (const auto& e : result.events) std::cerr << pfx << "async: " << e << "\n";
      std::cerr << pfx << "async: simulated t = 0 at CLOCK_REALTIME " << result.startup.t0_realtime_ns << " ns\n";
      for (const auto& in : result.inputs) {
        if (in.stale_total == 0 && in.deadline_missed_total == 0 && in.samples_rejected_total == 0) continue;
        // One write per line: the processes of a launch share stderr, and std::cerr writes each
        // << on its own, so pieces of lines of different processes would interleave.
        std::ostringstream line;
        line << pfx << "async: input " << in.component << " " << in.topic
             << (in.key ? " key " + std::to_string(*in.key) : std::string()) << ": " << in.stale_total
             << " stale iterations, " << in.deadline_missed_total << " deadline misses, " << in.samples_rejected_total
             << " samples rejected\n";
        std::cerr << line.str();
      }
      // For the run's summary, which the monitor's process and tandem launch merge.
      write_async_input_counts(run_dir, proc->name, run_id, result.inputs);
    } else {
      for (const auto& e : result.events) std::cerr << pfx << "lock-step: " << e << "\n";
    }
    for (auto& [id, f] : digest_files) f.close();
    int record_failure = 0;
    const bool has_recorder = std::any_of(deploy.components.begin(), deploy.components.end(),
                                          [](const ComponentSpec& c) { return c.kind == "recorder"; });
    if (has_recorder && result.exit_code != 0) {
      // An aborted run still leaves a valid file of what was recorded (no draining: the abort
      // must end within the lease).
      for (const auto& cname : proc->components)
        if (auto* rec = dynamic_cast<recorder::RecorderComponent*>(exec.component(deploy.component(cname).component_id))) {
          try {
            rec->close_now("aborted: " + result.message);
          } catch (const std::exception& e) {
            std::cerr << pfx << "recorder: " << e.what() << "\n";
          }
        }
    }
    if (has_recorder && result.exit_code == 0) {
      // The producers' counts (one file per process), and the recorder's check against them:
      // here when the whole run is in this process, else by tandem launch after every process.
      const recorder::TopicKeyCounts written = written_counts(exec, deploy, *proc);
      fs::create_directories(run_dir / "counts");
      recorder::write_counts((run_dir / "counts" / ("written-" + proc->name + ".json")).string(), written);
      for (const auto& cname : proc->components) {
        auto* rec = dynamic_cast<recorder::RecorderComponent*>(exec.component(deploy.component(cname).component_id));
        if (!rec) continue;
        const bool all_here = deploy.processes.size() == 1;
        // Lock-step: drain until the counts are equal; async: until nothing new arrives.
        rec->finish(all_here && mode == transport::RunMode::Lockstep ? &written : nullptr);
        recorder::write_counts((run_dir / "counts" / "recorded.json").string(), rec->recording().counts());
        std::cerr << pfx << "recorded " << rec->recording().messages() << " messages, "
                  << fs::file_size(rec->path()) << " bytes: " << rec->path() << "\n";
        if (all_here) record_failure = check_recording_counts(written, rec->recording().counts(), rec->topic_names(), mode, pfx);
      }
    }
    if (monitor) {
      nlohmann::json summary = monitor->write_summary(result, transport::to_string(vendor), deploy.name);
      if (mode == transport::RunMode::Async) {
        try {  // the summary is written already: a failed merge must not fail the run
          summary = merge_async_input_counts_into_summary(run_dir, deploy, run_id, "the monitor's process " + proc->name);
        } catch (const std::exception& e) {
          std::cerr << pfx << "async input counts not merged into the summary: " << e.what() << "\n";
        }
      }
      if (result.exit_code == 0) std::cout << pfx << "summary (" << (run_dir / "summary.json").string() << "):\n"
                                           << summary.dump(2) << "\n";
    }
    if (result.exit_code != 0) {
      std::cerr << pfx << "run aborted: " << result.message << std::endl;
      // Leave at once: the ABORT samples are out, and tearing down a participant whose peer
      // died can take seconds; an abort must end within the lease plus 1 s.
      std::cout.flush();
      std::_Exit(result.exit_code);
    }
    std::cerr << pfx << "done: " << scenario.steps << " steps, real-time factor " << result.realtime_factor
              << ", final digest " << std::hex << result.final_digest << std::dec << "\n";
    return record_failure;
  } catch (const std::exception& e) {
    std::cerr << pfx << "error: " << e.what() << "\n";
    return 1;
  }
}

std::string describe_exit(int status) {
  if (WIFEXITED(status)) return "exited with code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("was killed by signal ") + strsignal(WTERMSIG(status));
  return "ended";
}

// ---- tandem launch ---------------------------------------------------------------------

namespace {

volatile sig_atomic_t g_stop_signal = 0;
void on_stop_signal(int sig) { g_stop_signal = sig; }

struct Child {
  std::string process;
  pid_t pid = -1;
  bool running = true;
  int status = 0;
};

bool failed(int status) { return !(WIFEXITED(status) && WEXITSTATUS(status) == 0); }

}  // namespace

int launch(const RunArgs& a, const std::string& self_exe) {
  std::vector<Child> children;
  try {
    // Check everything before starting anything: a bad file must not leave half a run behind.
    Scenario scenario = load_scenario(a.scenario_path, a.overrides, a.duration_s);
    Deployment deploy = load_deployment(a.deploy_path);
    if (a.record) add_recorder(deploy, *a.record);
    if (a.host) {
      check_host_is_here(deploy, *a.host);
    } else if (!deploy.hosts.empty()) {
      std::string names;
      for (const auto& h : deploy.hosts) names += (names.empty() ? "" : ", ") + h.name;
      throw config::ConfigError(deploy.file + ": places its processes on hosts " + names +
                                ": on each host, start that host's processes with --host NAME");
    }
    const std::vector<const ProcessSpec*> procs = deploy.processes_on(a.host.value_or(""));
    if (procs.empty()) throw config::ConfigError(deploy.file + ": host '" + *a.host + "' has no processes");
    for (const ProcessSpec* p : procs) {
      const std::string v = (p->vendor == "default" && a.dds) ? *a.dds : p->vendor;
      const transport::Vendor vendor = resolve_vendor(v, deploy.file + ": process " + p->name);
      if (a.secure_dir) process_security(*a.secure_dir, deploy, *p, vendor);
    }
    const uint32_t domain = a.domain.value_or(deploy.domain_id);
    const transport::QosProfiles qos_profiles = transport::load_qos_or_default(a.qos_path);
    transport::default_topic_table().check_profiles(qos_profiles);
    const std::string name = run_name(a, scenario, deploy);
    const uint64_t run_id = a.run_id.value_or(a.host ? config_run_id(scenario, domain)
                                                     : static_cast<uint64_t>(realtime_ns()) ^ scenario.config_hash);
    // The monitor's process shows progress; the others stay quiet.
    std::string progress_process;
    for (const ProcessSpec* p : procs)
      for (const auto& c : p->components)
        if (deploy.component(c).kind == "monitor") progress_process = p->name;

    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);

    for (const ProcessSpec* pp : procs) {
      const ProcessSpec& p = *pp;
      std::vector<std::string> argv = {self_exe, "run", "--scenario", a.scenario_path, "--deploy", a.deploy_path,
                                       "--process", p.name, "--name", name, "--runs-dir", a.runs_dir,
                                       "--run-id", std::to_string(run_id), "--mode", transport::to_string(a.mode),
                                       "--rtf", std::to_string(a.realtime_factor), "--log-prefix", "[" + p.name + "] "};
      if (a.dds) argv.insert(argv.end(), {"--dds", *a.dds});
      if (a.domain) argv.insert(argv.end(), {"--domain", std::to_string(*a.domain)});
      if (a.qos_path) argv.insert(argv.end(), {"--qos", *a.qos_path});
      if (a.secure_dir) argv.insert(argv.end(), {"--secure", *a.secure_dir});
      if (a.duration_s) argv.insert(argv.end(), {"--duration-s", std::to_string(*a.duration_s)});
      for (const auto& o : a.overrides) argv.insert(argv.end(), {"--set", o});
      if (p.name != progress_process) argv.push_back("--no-progress");
      if (!a.digests) argv.push_back("--no-digests");
      if (a.record) argv.insert(argv.end(), {"--record", *a.record});
      const pid_t pid = spawn_child(argv, std::nullopt, "launch");
      if (pid < 0) throw std::runtime_error("launch: fork failed");
      children.push_back({p.name, pid});
    }

    const auto lease = std::chrono::nanoseconds(
        transport::default_topic_table().qos("tandem/progress", a.mode, qos_profiles).liveliness_lease_ns);
    std::string first_failure;
    std::optional<Clock::time_point> kill_at;
    for (;;) {
      int status = 0;
      const pid_t pid = waitpid(-1, &status, WNOHANG);
      if (pid > 0) {
        for (auto& c : children) {
          if (c.pid != pid) continue;
          c.running = false;
          c.status = status;
          if (failed(status) && first_failure.empty()) {
            first_failure = "process " + c.process + " " + describe_exit(status);
            // The others detect the loss themselves (naming it) within the lease; then stop them.
            kill_at = Clock::now() + lease + std::chrono::milliseconds(1500);
          }
        }
      }
      if (g_stop_signal && !kill_at) {
        first_failure = std::string("launcher interrupted by signal ") + strsignal(g_stop_signal);
        for (auto& c : children)
          if (c.running) kill(c.pid, SIGTERM);
        kill_at = Clock::now() + std::chrono::seconds(3);
      }
      if (std::none_of(children.begin(), children.end(), [](const Child& c) { return c.running; })) break;
      if (kill_at && Clock::now() > *kill_at) {
        for (auto& c : children)
          if (c.running) kill(c.pid, SIGKILL);
      }
      if (pid <= 0) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    // Every process of this host has ended: the summary gets all their async input counts.
    const fs::path summary_file = fs::path(a.runs_dir) / name / "summary.json";
    if (a.mode == transport::RunMode::Async && fs::exists(summary_file)) {
      try {
        const nlohmann::json s = merge_async_input_counts_into_summary(summary_file.parent_path(), deploy, run_id, "tandem launch");
        const auto& ai = s.at("async_inputs");
        std::cerr << "launch: async inputs of " << ai.at("by_process").size() << " processes: " << ai.at("stale_iterations")
                  << " stale iterations, " << ai.at("deadline_misses") << " deadline misses, " << ai.at("samples_rejected")
                  << " samples rejected (" << summary_file.string() << ")\n";
        if (!ai.at("processes_missing").empty()) std::cerr << "launch: no async input counts from " << ai.at("processes_missing").dump() << "\n";
        for (const auto& [p, why] : ai.at("processes_unreadable").items()) std::cerr << "launch: async input counts of " << p << ": " << why.get<std::string>() << "\n";
      } catch (const std::exception& e) {
        std::cerr << "launch: async input counts not merged into " << summary_file.string() << ": " << e.what() << "\n";
      }
    }
    if (!first_failure.empty()) {
      std::cerr << "launch: " << first_failure << "\n";
      for (const auto& c : children)
        std::cerr << "launch:   " << c.process << " " << describe_exit(c.status) << "\n";
      return 2;
    }
    // With a recorder among this host's processes (and every producer here: a recorder of a
    // multi-host run is checked against this host's producers only where all are here).
    const bool recorder_here = std::any_of(procs.begin(), procs.end(), [&](const ProcessSpec* p) {
      return std::any_of(p->components.begin(), p->components.end(),
                         [&](const std::string& c) { return deploy.component(c).kind == "recorder"; });
    });
    if (recorder_here && procs.size() == deploy.processes.size()) {
      // Every process wrote what its producers wrote; the recorder what it recorded.
      const fs::path counts = fs::path(a.runs_dir) / name / "counts";
      recorder::TopicKeyCounts written;
      for (const ProcessSpec* p : procs)
        for (const auto& [tk, n] : recorder::read_counts((counts / ("written-" + p->name + ".json")).string())) written[tk] += n;
      const recorder::TopicKeyCounts recorded = recorder::read_counts((counts / "recorded.json").string());
      std::vector<std::string> topics;
      for (const auto& t : transport::default_topic_table().topics()) topics.push_back(t.name);
      if (check_recording_counts(written, recorded, topics, a.mode, "launch: ") != 0) return 2;
      uint64_t total = 0;
      for (const auto& [tk, n] : recorded) total += n;
      const fs::path file = !a.record || a.record->empty() ? fs::path(a.runs_dir) / name / "run.mcap" : fs::path(*a.record);
      std::error_code ec;
      const auto bytes = fs::file_size(file, ec);
      std::cerr << "launch: recorded " << file.string() << ": " << (ec ? 0 : bytes) << " bytes, " << total << " messages\n";
    }
    return 0;
  } catch (const std::exception& e) {
    for (auto& c : children)
      if (c.running) kill(c.pid, SIGKILL);
    for (auto& c : children)
      if (c.running) waitpid(c.pid, nullptr, 0);
    std::cerr << "launch: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace tandem::app
