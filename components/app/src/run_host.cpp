// `tandem run`: executes the RunPlan of this process. Before the run: the run directory, the
// participant, the RunConfig handshake, the digest files; the executor runs the components and
// calls each one's end_run; after it: the run's reports, this process's count files, and the
// exit code. Nothing here knows a concrete component type.
#include "run_host.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "async_counts.hpp"
#include "bounded_close.hpp"
#include "deployment.hpp"
#include "progress_display.hpp"
#include "run_plan.hpp"
#include "security_plan.hpp"
#include "tandem/common/json_reader.hpp"
#include "tandem/recorder/raw_recorder.hpp"
#include "tandem/recorder/recorder_component.hpp"
#include "tandem/runtime/executor.hpp"
#include "tandem/transport/net_address.hpp"
#include "tandem/transport/qos_loader.hpp"

namespace tandem::app {

using scenario::Scenario;

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

/// How long a finished run's teardown may take (it takes milliseconds unless the vendor hangs).
constexpr std::chrono::seconds kTeardownBound{20};

/// One write per line: the processes of a launch share stderr, and std::cerr writes each <<
/// on its own, so pieces of lines of different processes would interleave.
void log_line(const std::string& pfx, const std::string& text) { std::cerr << (pfx + text + "\n"); }

/// Every process checks that it runs the same configuration as the owner: a process started
/// with another scenario file, overrides or duration must not join (it would diverge silently).
/// The owner's writer is returned: it must live as long as the run, so that processes that
/// join later still get the transient-local RunConfig.
transport::Writer<msg::RunConfig> exchange_run_config(transport::Participant& participant, const runtime::QosResolver& qos,
                                                      const Scenario& s, const RunPlan& plan,
                                                      std::chrono::milliseconds timeout) {
  const std::string topic = "tandem/run_config";
  auto reader = participant.create_reader<msg::RunConfig>(topic, qos(topic));
  transport::Writer<msg::RunConfig> writer;
  if (plan.owner) {
    writer = participant.create_writer<msg::RunConfig>(topic, qos(topic));
    msg::RunConfig rc;
    rc.header.run_id = plan.run_id;
    rc.scenario = s.name.substr(0, 64);
    rc.mode = transport::to_string(plan.mode);
    rc.config_hash = s.config_hash;
    for (const auto& m : plan.roster) rc.roster.push_back({m.component_id, m.name.substr(0, 64), m.kind.substr(0, 64)});
    rc.config_json = s.effective.dump();
    writer.write(rc);
  }
  const auto t0 = Clock::now();
  std::optional<msg::RunConfig> other_run;  // the last RunConfig of another run: named on timeout
  for (;;) {
    const uint64_t gen = participant.notifier().generation();
    for (const auto& rc : reader.take()) {
      if (rc.header.run_id != plan.run_id) {
        other_run = rc;
        continue;
      }
      if (rc.config_hash != s.config_hash) {
        throw runtime::RunError("configuration mismatch: RunConfig of run " + std::to_string(plan.run_id) + " has hash " +
                                std::to_string(rc.config_hash) + ", this process loaded " + s.file + " with hash " +
                                std::to_string(s.config_hash));
      }
      if (rc.mode != transport::to_string(plan.mode)) {
        throw runtime::RunError("configuration mismatch: the run is " + rc.mode + ", this process was started " +
                                transport::to_string(plan.mode));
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
      throw runtime::RunError("start: no RunConfig for run " + std::to_string(plan.run_id) + " within " +
                              std::to_string(timeout.count() / 1000) + " s (" + hint + ")");
    }
    participant.notifier().wait_for(gen, std::chrono::milliseconds(50));
  }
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

/// The per-step digest files of the plan, open for the run.
class DigestFiles {
 public:
  explicit DigestFiles(const RunPlan& plan) {
    for (const auto& [id, path] : plan.digest_files) {
      fs::create_directories(path.parent_path());
      files_[id].open(path, std::ios::binary | std::ios::trunc);
    }
  }
  bool empty() const { return files_.empty(); }
  void write(uint32_t id, uint64_t digest) { files_[id].write(reinterpret_cast<const char*>(&digest), sizeof digest); }
  void close() {
    for (auto& [id, f] : files_) f.close();
  }

 private:
  std::map<uint32_t, std::ofstream> files_;
};

/// What an async run says about itself: start-up, membership, and the inputs with anything to
/// report; then this process's count file for the summary.
void report_async(const RunPlan& plan, const runtime::RunResult& result, const std::string& pfx) {
  auto name_of = [&plan](uint32_t id) {
    for (const auto& m : plan.roster)
      if (m.component_id == id) return m.name;
    return std::to_string(id);
  };
  for (const auto& [id, held] : result.startup.held_s) {
    std::ostringstream line;
    line << "start-up: " << name_of(id) << " held its initial state for " << held << " s until its inputs arrived";
    log_line(pfx, line.str());
  }
  if (result.startup.all_running_after_s) {
    std::ostringstream line;
    line << "start-up: every member running after " << *result.startup.all_running_after_s << " s";
    log_line(pfx, line.str());
  }
  for (const auto& e : result.membership_changes) log_line(pfx, "async: " + e);
  log_line(pfx, "async: simulated t = 0 at CLOCK_REALTIME " + std::to_string(result.startup.t0_realtime_ns) + " ns");
  for (const auto& in : result.inputs) {
    if (in.stale_total == 0 && in.deadline_missed_total == 0 && in.samples_rejected_total == 0) continue;
    std::ostringstream line;
    line << "async: input " << in.component << " " << in.topic
         << (in.key ? " key " + std::to_string(*in.key) : std::string()) << ": " << in.stale_total
         << " stale iterations, " << in.deadline_missed_total << " deadline misses, " << in.samples_rejected_total
         << " samples rejected";
    log_line(pfx, line.str());
  }
  // For the run's summary, which the monitor's process and tandem launch merge.
  write_async_input_counts(plan.run_dir, plan.process.name, plan.run_id, result.inputs);
}

/// The inputs of a lock-step run whose readers rejected samples. tandem's own writers put only
/// samples of the topic's type on the wire, so these came from outside the run: payloads that
/// did not decode or broke the IDL's bounds (robustness.md, "Garbage from a raw DDS writer").
/// None of them was filed: the run computed what it would have computed without them.
void report_rejected_lockstep(const runtime::RunResult& result, const std::string& pfx) {
  std::set<std::pair<std::string, std::string>> readers;  // one reader per component and topic, all keys
  for (const auto& in : result.inputs) {
    if (in.samples_rejected_total == 0 || !readers.emplace(in.component, in.topic).second) continue;
    std::ostringstream line;
    line << "lock-step: input " << in.component << " " << in.topic << ": " << in.samples_rejected_total
         << " samples rejected by the reader (not decodable as the topic's type, or outside its bounds)";
    log_line(pfx, line.str());
  }
}

/// The components' end reports, in the order they were added; true if one failed.
bool print_end_reports(const runtime::RunResult& result, const std::string& pfx) {
  bool failed = false;
  for (const auto& r : result.end_reports) {
    for (const auto& line : r.report.log) log_line(pfx, line);
    if (r.report.failure) log_line(pfx, r.component + ": " + *r.report.failure);
    failed = failed || r.report.failure;
  }
  return failed;
}

/// This process's duties after the run (run_plan.hpp), and the components' end reports.
/// Returns the exit code of a run that was done: 0, or 2 when a component's check failed.
int finish_done_run(const RunPlan& plan, const Deployment& deploy, const runtime::RunResult& result,
                    const std::string& pfx) {
  if (plan.write_written_counts) {
    // The producers' counts, one file per process: tandem launch checks the recording against
    // all of them once every process has ended.
    fs::create_directories(plan.run_dir / "counts");
    recorder::write_counts((plan.run_dir / "counts" / ("written-" + plan.process.name + ".json")).string(),
                           recorder::topic_key_counts(result.written));
  }
  if (plan.merge_async_counts) {
    try {  // the summary is written already: a failed merge must not fail the run
      merge_async_input_counts_into_summary(plan.run_dir, deploy, plan.run_id, "the monitor's process " + plan.process.name);
    } catch (const std::exception& e) {
      log_line(pfx, std::string("async input counts not merged into the summary: ") + e.what());
    }
  }
  return print_end_reports(result, pfx) ? 2 : 0;
}

/// Runs the plan: the participant, the handshake, the components, the reports. Returns the
/// exit code of a run that was done; an aborted run leaves the process from here.
int execute(const RunPlan& plan, const Scenario& scenario, const Deployment& deploy, const RunArgs& a) {
  const std::string& pfx = a.log_prefix;
  const transport::QosProfiles qos_profiles = transport::load_qos_or_default(a.qos_path);
  const transport::TopicTable& topics = transport::default_topic_table();
  topics.check_profiles(qos_profiles);
  const runtime::QosResolver qos = [&topics, &qos_profiles, mode = plan.mode](const std::string& topic) {
    return topics.qos(topic, mode, qos_profiles);
  };
  fs::create_directories(plan.run_dir);
  if (plan.owner) std::ofstream(plan.run_dir / "effective-config.json") << scenario.effective.dump(2) << "\n";
  if (!plan.process.host.empty()) check_host_is_here(deploy, plan.process.host);
  if (!plan.start_warning.empty()) log_line(pfx, "warning: " + plan.start_warning);

  transport::ParticipantOptions popts;
  popts.vendor = plan.vendor;
  popts.domain_id = plan.domain_id;
  popts.name = "tandem-" + plan.process.name;
  if (plan.process.network) popts.network = *plan.process.network;
  if (!env_switch_on("TANDEM_SHARED_MEMORY")) popts.network.same_host_shared_memory = false;
  // tandem launch runs a RouDi for its children (launch_host.cpp); a process may share memory
  // through it where its vendor and the deployment allow (NetworkConfig::shared_memory_daemon).
  if (const char* d = std::getenv("TANDEM_SHARED_MEMORY_DAEMON"); d && std::string(d) == "iceoryx")
    popts.network.shared_memory_daemon = true;
  if (a.secure_dir) popts.security = process_security(*a.secure_dir, deploy, deploy.process(plan.process.name), plan.vendor);
  popts.batch_writes = plan.mode == transport::RunMode::Lockstep && env_switch_on("TANDEM_WRITE_BATCH");
  auto participant = transport::make_participant(popts);

  runtime::RunOptions ro;
  ro.mode = plan.mode;
  ro.steps = plan.steps;
  ro.run_id = plan.run_id;
  ro.window_steps = plan.window_steps;
  ro.progress_every_steps = plan.progress_every_steps;
  ro.realtime_factor = plan.realtime_factor;
  auto run_config_writer = exchange_run_config(*participant, qos, scenario, plan, ro.start_timeout);

  DigestFiles digests(plan);
  if (!digests.empty()) ro.on_digest = [&digests](uint32_t id, runtime::Step, uint64_t d) { digests.write(id, d); };
  ProgressDisplay display(pfx + scenario.name, a.progress);
  ro.on_progress = [&display](runtime::Step done, uint64_t total, double wall_s) { display.update(done, total, wall_s); };
  std::optional<IgnoredLiveTracks> ignored_live_tracks;
  if (plan.report_ignored_live_tracks) ignored_live_tracks.emplace(*participant, qos_profiles);

  std::unique_ptr<runtime::Executor> exec = runtime::make_executor(*participant, qos, plan.roster, ro);
  for (const auto& c : plan.components) exec->add(c.member, runtime::ComponentRegistry::instance().make(c.context));
  const runtime::RunResult result = exec->run();
  display.finish();
  digests.close();
  if (ignored_live_tracks)
    if (const std::string w = ignored_live_tracks->finish(); !w.empty()) log_line(pfx, "warning: " + w);
  if (plan.mode == transport::RunMode::Async) report_async(plan, result, pfx);
  if (plan.mode == transport::RunMode::Lockstep) report_rejected_lockstep(result, pfx);
  for (const auto& e : result.late_members) log_line(pfx, "lock-step: " + e);
  if (result.status != runtime::RunStatus::Done) {
    print_end_reports(result, pfx);
    log_line(pfx, "run aborted: " + result.message);
    // Leave at once: the ABORT samples are out, and tearing down a participant whose peer
    // died can take seconds; an abort must end within the lease plus 1 s.
    std::cout.flush();
    std::cerr.flush();
    std::_Exit(result.exit_code());
  }
  std::ostringstream done;
  done << "done: " << plan.steps << " steps, real-time factor " << result.realtime_factor << ", final digest " << std::hex
       << result.final_digest;
  log_line(pfx, done.str());
  // Last, so that the human summary (the monitor's report) ends the process's log.
  const int code = finish_done_run(plan, deploy, result, pfx);
  close_bounded(std::string("the ") + transport::to_string(plan.vendor) + " participant", kTeardownBound, code,
                [&](const std::string& warning) { log_line(pfx, warning); }, [&] {
    exec.reset();
    ignored_live_tracks.reset();
    run_config_writer = {};
    participant.reset();
  });
  return code;
}

}  // namespace

// An on/off switch of the environment, on when unset; anything else is an error naming it.
// TANDEM_WRITE_BATCH: lock-step runs batch each round of steps' writes where the vendor can
// (Cyclone). TANDEM_SHARED_MEMORY: same-host shared memory (NetworkConfig::
// same_host_shared_memory) stays as the deployment says. Off, each is measured against on by
// tests/bench/bench_speed.py.
bool env_switch_on(const char* name) {
  const char* env = std::getenv(name);
  if (!env || std::string(env) == "on") return true;
  if (std::string(env) == "off") return false;
  throw config::ConfigError(std::string(name) + "='" + env + "' is not on or off");
}

void check_host_is_here(const Deployment& d, const std::string& host) {
  const HostSpec& h = d.host(host);
  if (!transport::is_local_ipv4(h.interface_address))
    throw config::ConfigError(d.file + ": host '" + h.name + "' has interface " + h.interface_address +
                              ", which is not an address of this machine (is this host '" + h.name + "'?)");
}

int run_here(const RunArgs& a) {
  try {
    const Scenario scenario = scenario::load_scenario(a.scenario_path, a.overrides, a.duration_s);
    const Deployment deploy = run_deployment(a);
    const RunPlan plan = make_run_plan(a, scenario, deploy, read_qos_source(a.qos_path));
    return execute(plan, scenario, deploy, a);
  } catch (const std::exception& e) {
    log_line(a.log_prefix, std::string("error: ") + e.what());
    return 1;
  }
}

}  // namespace tandem::app
