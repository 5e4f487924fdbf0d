// `tandem inject`: publish obstacle tracks into a run, as any outside application could.
//
// Live (async runs only; a lock-step run ignores live tracks and says so): rows from a file, from stdin ("-") or from a constant-velocity pattern go
// out at their times on the wall clock, on tandem/obstacle_track (single updates, the
// default) or tandem/obstacle_tracks (--sets: the rows of one time and source as one set),
// with the header's run id, step and producer 0: an outside application knows none of them.
// Stamps are CLOCK_REALTIME: the start of playback plus the row's stamp_s.
// Lock-step (--lockstep FILE): joins a lock-step run as a roster member (the deployment's
// track_player "tracks-<id>") and plays the file at the run's steps, so the run's digests are
// the same every time.
// Secured runs (--secure DIR): live, the participant authenticates as an external obstacle source
// (--identity NAME, made by `tandem security init DIR --obstacle-source NAME`), whose permissions
// allow writing obstacle tracks only; with --lockstep, as the deployment process it hosts.
#include <chrono>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <thread>

#include "deployment.hpp"
#include "run_host.hpp"
#include "security_plan.hpp"
#include "tandem/obstacles/track_file.hpp"
#include "tandem/transport/qos_loader.hpp"
#include "tandem/transport/topics.hpp"
#include "tandem/transport/transport.hpp"
#include "tandem/transport/vendor.hpp"
#include "tandem/transport/wall_clock.hpp"
#include "verb.hpp"

namespace tandem::app {

namespace {

constexpr const char* kColumnsHelp = R"(Live tracks are for async runs only: a lock-step run does not read them (a live sample has no
step, so its digests would depend on when it arrived) and says so at its end ("ignored N live
tracks"). For outside tracks in a lock-step run, play a file at the run's steps: --lockstep FILE.

Track files: one observation per line, CSV or JSON lines (a line starting with '{' is JSON);
blank lines and '#' comments are skipped; an optional CSV header line must name the columns:
  t_s,source_id,track_id,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,ex_m,ey_m,ez_m[,stamp_s[,valid_s]]
  {"t_s": 0.5, "source_id": 7, "track_id": 1, "p_world_m": [0, 0, 5], "v_world_m_s": [1, 0, 0],
   "extent_m": [0.5, 0.5, 0.5], "stamp_s": 0.5, "valid_s": 1.0}
t_s      [s] when the row is sent, from the start of playback (lock-step: the run's t); non-decreasing
source_id, track_id   the source (declared in the scenario's external_sources) and its track
x,y,z    [m] position at the stamp, world frame (x north, y west, z up)
vx..vz   [m/s] velocity; the controller extrapolates the position with it
ex..ez   [m] half extent of the bounding box (0 for a point)
stamp_s  [s] observation time on the t_s axis (default t_s)
valid_s  [s] the track is valid from its stamp for this long (default 1)
CSV numbers may be nan, inf, -inf: they are sent as such (the controller rejects and counts them).
A line that cannot be read is an error naming the line and the field; nothing is sent after it.)";

Eigen::Vector3d vec3(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

struct InjectArgs {
  std::string input;                     // file, "-" for stdin; empty with --pattern
  std::optional<std::string> lockstep_file;
  bool sets = false;
  std::string source_name = "inject";
  double wait_for_reader_s = 10.0;
  // pattern
  bool pattern = false;
  uint32_t source_id = 7, track_id = 1;
  std::vector<double> position{0, 0, 0}, velocity{0, 0, 0}, extent{0, 0, 0};
  double rate_hz = 10.0, duration_s = 10.0, valid_s = 1.0;
  // transport
  std::optional<std::string> dds;
  uint32_t domain = 0;
  std::optional<std::string> secure_dir;  // DDS Security: a tandem security init directory
  std::optional<std::string> identity;    // live: the obstacle source's identity in it
  RunArgs run;                           // --lockstep: the run to join
};

msg::ObstacleTrack to_msg(const obstacles::TrackRow& r, int64_t t0_real_ns, const std::string& name) {
  msg::ObstacleTrack t;
  t.source_id = r.source_id;
  t.track_id = r.track_id;
  t.p_world_m = {r.p_world_m.x(), r.p_world_m.y(), r.p_world_m.z()};
  t.v_world_m_s = {r.v_world_m_s.x(), r.v_world_m_s.y(), r.v_world_m_s.z()};
  t.extent_m = {r.extent_m.x(), r.extent_m.y(), r.extent_m.z()};
  t.stamp_ns = t0_real_ns + r.stamp_ns;
  t.valid_from_ns = t.stamp_ns;
  t.valid_until_ns = t.stamp_ns + r.valid_ns;
  t.source = name.substr(0, 32);
  return t;
}

/// Waits up to `wait_s` for a reader (the controller) to match, so that the first rows are not
/// written into the void; sends anyway after that, saying so.
void wait_for_reader(const std::function<int()>& matched_readers, double wait_s) {
  const auto t_wait = std::chrono::steady_clock::now();
  while (matched_readers() == 0) {
    if (std::chrono::steady_clock::now() - t_wait > std::chrono::duration<double>(wait_s)) {
      std::cerr << "inject: no reader matched within " << wait_s << " s; sending anyway\n";
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

int inject_live(const InjectArgs& a) {
  const transport::Vendor vendor = resolve_vendor("default", a.dds, "tandem inject --dds");
  transport::ParticipantOptions popts;
  popts.vendor = vendor;
  popts.domain_id = a.domain;
  popts.name = "tandem-inject";
  if (a.secure_dir) {
    // The participant's name is its identity's CN, as the run's processes have theirs.
    popts.security = source_security(*a.secure_dir, *a.identity, vendor);
    popts.name = *a.identity;
  }
  auto participant = transport::make_participant(popts);
  const auto& topics = transport::default_topic_table();
  const auto& profiles = transport::default_qos_profiles();
  transport::Writer<msg::ObstacleTrack> single;
  transport::Writer<msg::ObstacleTrackSet> sets;
  if (a.sets) {
    sets = participant->create_writer<msg::ObstacleTrackSet>(
        "tandem/obstacle_tracks", topics.qos("tandem/obstacle_tracks", transport::RunMode::Async, profiles));
  } else {
    single = participant->create_writer<msg::ObstacleTrack>(
        "tandem/obstacle_track", topics.qos("tandem/obstacle_track", transport::RunMode::Async, profiles));
  }
  wait_for_reader([&] { return a.sets ? sets.status().matched_readers : single.status().matched_readers; },
                  a.wait_for_reader_s);
  std::unique_ptr<std::istream> file;
  std::istream* in = &std::cin;
  std::vector<obstacles::TrackRow> pattern_rows;
  if (a.pattern) {
    pattern_rows = obstacles::constant_velocity_rows(a.source_id, a.track_id, vec3(a.position), vec3(a.velocity),
                                                     vec3(a.extent), a.rate_hz, a.duration_s, a.valid_s);
  } else if (a.input != "-") {
    file = std::make_unique<std::ifstream>(a.input);
    if (!*file) throw obstacles::TrackFileError(a.input + ": cannot open file");
    in = file.get();
  }
  obstacles::TrackReader reader(*in, a.input == "-" ? "stdin" : a.input);
  std::size_t next_pattern = 0;
  auto next_row = [&]() -> std::optional<obstacles::TrackRow> {
    if (a.pattern) return next_pattern < pattern_rows.size() ? std::optional(pattern_rows[next_pattern++]) : std::nullopt;
    return reader.next();
  };
  const auto t0 = std::chrono::steady_clock::now();
  const int64_t t0_real = transport::realtime_ns();
  uint64_t written = 0;
  std::optional<obstacles::TrackRow> row = next_row();
  while (row) {
    std::this_thread::sleep_until(t0 + std::chrono::nanoseconds(row->t_ns));
    if (a.sets) {
      msg::ObstacleTrackSet set;
      set.source_id = row->source_id;
      const int64_t t = row->t_ns;
      const uint32_t src = row->source_id;
      while (row && row->t_ns == t && row->source_id == src && set.tracks.size() < 2048) {
        set.tracks.push_back(to_msg(*row, t0_real, a.source_name));
        row = next_row();
      }
      sets.write(set);
      written += set.tracks.size();
    } else {
      single.write(to_msg(*row, t0_real, a.source_name));
      ++written;
      row = next_row();
    }
  }
  // Let the last samples leave before the writer goes (reliable, transient-local).
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  std::cerr << "inject: " << written << " tracks written on " << transport::to_string(vendor) << ", domain "
            << a.domain << "\n";
  return 0;
}

/// --lockstep FILE: hosts the deployment's track_player process (or --process) in the run.
int inject_lockstep(const InjectArgs& a, bool domain_given) {
  if (a.run.scenario_path.empty() || a.run.deploy_path.empty())
    throw CLI::ValidationError("--lockstep", "needs --scenario and --deploy of the run to join");
  obstacles::read_track_file(*a.lockstep_file);  // a bad line is named before the run is joined
  if (a.identity)
    throw CLI::ValidationError("--identity", "is for live injection; with --lockstep the deployment "
                                             "process's identity of --secure is used");
  RunArgs r = a.run;
  r.mode = transport::RunMode::Lockstep;
  r.dds = a.dds;
  if (domain_given) r.domain = a.domain;
  r.track_file = *a.lockstep_file;
  r.progress = false;
  r.log_prefix = "[inject] ";
  r.secure_dir = a.secure_dir;
  if (!r.process) {
    const Deployment d = load_deployment(r.deploy_path);
    for (const auto& p : d.processes)
      if (d.has_kind(&p, ComponentKind::TrackPlayer)) r.process = p.name;
    if (!r.process) throw CLI::ValidationError("--deploy", r.deploy_path + " has no track_player component");
  }
  return run_here(r);
}

/// The options of live injection (file, stdin or pattern) and the transport.
void add_live_options(CLI::App* cmd, InjectArgs& a) {
  cmd->add_option("input", a.input, "track file (CSV or JSON lines), or - for stdin");
  cmd->add_flag("--sets", a.sets, "live: publish the rows of one time and source as one ObstacleTrackSet "
                                  "(tandem/obstacle_tracks) instead of single tracks (tandem/obstacle_track)");
  cmd->add_option("--source-name", a.source_name, "live: the tracks' human-readable source name");
  cmd->add_option("--wait-for-reader-s", a.wait_for_reader_s, "live: wait this long for a reader to match first");
  auto* pat = cmd->add_flag("--pattern", a.pattern, "live: a point moving at constant velocity instead of a file");
  cmd->add_option("--source-id", a.source_id, "pattern: source id")->needs(pat);
  cmd->add_option("--track-id", a.track_id, "pattern: track id")->needs(pat);
  cmd->add_option("--position", a.position, "pattern: x,y,z [m] at t = 0")->expected(3)->delimiter(',')->needs(pat);
  cmd->add_option("--velocity", a.velocity, "pattern: vx,vy,vz [m/s]")->expected(3)->delimiter(',')->needs(pat);
  cmd->add_option("--extent", a.extent, "pattern: half extent ex,ey,ez [m]")->expected(3)->delimiter(',')->needs(pat);
  cmd->add_option("--rate-hz", a.rate_hz, "pattern: rows per second")->check(CLI::Range(0.01, 1000.0))->needs(pat);
  cmd->add_option("--for-s", a.duration_s, "pattern: how long [s]")->check(CLI::PositiveNumber)->needs(pat);
  cmd->add_option("--valid-s", a.valid_s, "pattern: validity of each row [s]")->check(CLI::NonNegativeNumber)->needs(pat);
  cmd->add_option("--dds", a.dds, "vendor: fastdds or cyclonedds (default: $TANDEM_DDS, else cyclonedds); "
                                  "with --lockstep it replaces the deployment's \"default\"")
      ->check(CLI::IsMember({"fastdds", "cyclonedds", "local"}));
  cmd->add_option("--domain", a.domain, "DDS domain id")->check(CLI::Range(0, 232));
  cmd->add_option("--secure", a.secure_dir,
                  "DDS Security: the directory of `tandem security init`; live: with --identity, with --lockstep: "
                  "the deployment process's identity");
  cmd->add_option("--identity", a.identity,
                  "live, with --secure: the obstacle source's identity (made by security init --obstacle-source NAME)");
}

/// The options of --lockstep: the run to join.
void add_lockstep_options(CLI::App* cmd, InjectArgs& a) {
  cmd->add_option("--lockstep", a.lockstep_file,
                  "join a lock-step run as its track_player (tracks-<id>) and play FILE at the run's steps")
      ->check(CLI::ExistingFile);
  cmd->add_option("--scenario", a.run.scenario_path, "--lockstep: the run's scenario")->check(CLI::ExistingFile);
  cmd->add_option("--deploy", a.run.deploy_path, "--lockstep: the run's deployment (with a track_player)")->check(CLI::ExistingFile);
  cmd->add_option("--process", a.run.process, "--lockstep: the deployment process to host (default: the one with the track_player)");
  cmd->add_option("--run-id", a.run.run_id, "--lockstep: the run id (as given to the other processes)");
  cmd->add_option("--duration-s", a.run.duration_s, "--lockstep: the run's duration")->check(CLI::PositiveNumber);
  cmd->add_option("--runs-dir", a.run.runs_dir, "--lockstep: where run outputs go");
  cmd->add_option("--name", a.run.name, "--lockstep: the run's name");
  cmd->add_option("--set", a.run.overrides, "--lockstep: the run's scenario overrides");
}

}  // namespace

Verb add_inject_verb(CLI::App& app) {
  auto a = std::make_shared<InjectArgs>();
  auto* cmd = app.add_subcommand("inject", "publish obstacle tracks into a run (file, stdin or a pattern; --help lists the columns)");
  cmd->footer(kColumnsHelp);
  add_live_options(cmd, *a);
  add_lockstep_options(cmd, *a);
  return {cmd, [a, cmd]() -> int {
            try {
              if (a->lockstep_file) return inject_lockstep(*a, cmd->count("--domain") != 0);
              if (!a->pattern && a->input.empty()) throw CLI::ValidationError("input", "give a track file, - for stdin, or --pattern");
              if (a->pattern && !a->input.empty()) throw CLI::ValidationError("input", "give either a file or --pattern");
              if (a->secure_dir && !a->identity)
                throw CLI::ValidationError("--secure", "needs --identity NAME: the obstacle source made by "
                                                       "`tandem security init DIR --obstacle-source NAME`");
              if (a->identity && !a->secure_dir) throw CLI::ValidationError("--identity", "needs --secure DIR");
              return inject_live(*a);
            } catch (const std::exception& e) {  // a bad track file or option, or a run error
              std::cerr << "inject: error: " << e.what() << "\n";
              return 1;
            }
          }};
}

}  // namespace tandem::app
