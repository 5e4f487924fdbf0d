#include "tandem/runtime/executor.hpp"

#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <optional>
#include <sstream>
#include <thread>

#include "tandem/runtime/digest.hpp"
#include "tandem/runtime/process_probe.hpp"

namespace tandem::runtime {

namespace {

using Clock = std::chrono::steady_clock;
constexpr const char* kProgressTopic = "tandem/progress";
constexpr std::size_t kMaxStepDigests = 64;  // the bound of Progress.step_digests
// A member that has waited this long publishes the steps it completed since its last
// Progress: whoever waits for it in the window then sees its true step. Timing decides only
// when that sample goes out, never what any component computes.
constexpr auto kProgressIdle = std::chrono::milliseconds(2);
// Async start-up (wait_all_ready): the reason of a READY Progress whose process heard every member.
constexpr const char* kHeardEveryMember = "heard every member";

int64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

struct Executor::Local {
  RosterMember member;
  std::unique_ptr<Component> component;
  std::unique_ptr<PortSet> ports;
  std::unique_ptr<StepIO> io;
  transport::Writer<msg::Progress> progress;
  Step next_k = 0;
  bool done = false;
  uint64_t last_digest = 0;
  std::vector<uint64_t> unpublished_digests;  // lock-step: steps completed since the last Progress
  msg::ProgressState state = msg::ProgressState::PROGRESS_READY;
  // async start-up: the component holds its initial state until every input it needs arrived
  bool started = false;
  Clock::time_point last_republish{};
};

struct Executor::Impl {
  transport::Participant& participant;
  QosResolver qos;
  std::vector<RosterMember> roster;
  RunOptions opt;
  std::vector<std::unique_ptr<Local>> locals;
  transport::Reader<msg::Progress> progress_reader;
  std::map<uint32_t, MemberStatus> members;
  std::map<uint32_t, Clock::time_point> last_heard;
  struct Whereabouts {
    uint64_t host_tag = 0;
    int32_t pid = 0;
  };
  std::map<uint32_t, Whereabouts> whereabouts;  // of remote members, from their Progress
  const Whereabouts here{this_host_tag(), static_cast<int32_t>(getpid())};
  std::map<uint32_t, bool> reported_alive;  // lock-step: "silent but alive" said once per silence
  std::chrono::nanoseconds lease{std::chrono::seconds(2)};
  Clock::time_point last_heartbeat{};
  bool heard_every_member = false;  // async start-up: this process heard every member's Progress
  std::string abort_reason;
  // async start-up: when each member was first seen stepping, from this process's t_steps
  std::optional<Clock::time_point> t_steps;
  std::map<uint32_t, double> first_running_s;
  std::map<uint32_t, double> held_s;  // local members: how long each held its initial state
  std::map<uint32_t, bool> lost;      // async: members reported lost (the run goes on)
  std::vector<std::string> events;    // losses, rejoins (async) and late members (lock-step), in order
  std::map<uint32_t, int64_t> progress_stamp_ns;  // async: the header stamp of each member's last Progress
  int64_t t0_realtime_ns = 0;

  Impl(transport::Participant& p, QosResolver q, std::vector<RosterMember> r, RunOptions o)
      : participant(p), qos(std::move(q)), roster(std::move(r)), opt(std::move(o)) {
    for (const auto& m : roster) {
      MemberStatus status;
      status.member = m;
      members[m.component_id] = status;
    }
    const auto prof = qos(kProgressTopic);
    if (prof.liveliness_lease_ns != transport::kInfiniteNs) lease = std::chrono::nanoseconds(prof.liveliness_lease_ns);
    progress_reader = participant.create_reader<msg::Progress>(kProgressTopic, prof);
  }

  std::string member_name(uint32_t id) const {
    auto it = members.find(id);
    if (it == members.end()) return "component " + std::to_string(id);
    return it->second.member.name + " (id " + std::to_string(id) + ")";
  }

  void abort(const std::string& why) {
    if (abort_reason.empty()) abort_reason = why;
  }

  void publish_progress(Local& l, int64_t last_step, msg::ProgressState state, const std::string& reason = {}) {
    msg::Progress p;
    p.component_id = l.member.component_id;
    p.header.producer_id = l.member.component_id;
    p.header.step = last_step < 0 ? 0 : static_cast<Step>(last_step);
    p.header.run_id = opt.run_id;
    p.header.stamp_ns = opt.mode == RunMode::Lockstep ? std::max<int64_t>(last_step, 0) * kStepNs : realtime_ns();
    p.last_completed_step = last_step;
    p.state = state;
    p.digest = l.last_digest;
    const std::size_t n = std::min(l.unpublished_digests.size(), kMaxStepDigests);
    p.step_digests.assign(l.unpublished_digests.end() - static_cast<std::ptrdiff_t>(n), l.unpublished_digests.end());
    l.unpublished_digests.clear();
    p.reason = (reason.empty() && state == msg::ProgressState::PROGRESS_READY && heard_every_member ? kHeardEveryMember : reason).substr(0, 128);
    p.host_tag = here.host_tag;
    p.pid = here.pid;
    l.state = state;
    l.progress.write(p);
  }

  /// Publishes, for every local member, the steps completed since its last Progress.
  void publish_unpublished() {
    for (auto& l : locals) {
      if (!l->unpublished_digests.empty()) publish_progress(*l, static_cast<int64_t>(l->next_k) - 1, l->state);
    }
  }
  bool has_unpublished() const {
    return std::any_of(locals.begin(), locals.end(), [](const auto& l) { return !l->unpublished_digests.empty(); });
  }

  void heartbeat_if_due() {
    const auto now = Clock::now();
    if (now - last_heartbeat < lease / 4) return;
    last_heartbeat = now;
    for (auto& l : locals) publish_progress(*l, static_cast<int64_t>(l->next_k) - 1, l->state);
  }

  /// Takes every Progress sample; aborts on ABORT from anyone or on a regressed step.
  void poll_progress() {
    progress_reader.take_each([&](const msg::Progress& p) {
      if (p.header.run_id != opt.run_id) return;  // another run's leftovers
      auto it = members.find(p.component_id);
      if (it == members.end()) return;  // not in the roster: ignored (observers, strangers)
      // Our own components' progress is known here first-hand; their samples come back over
      // DDS later and would look like a regression.
      if (is_local(p.component_id)) return;
      MemberStatus& m = it->second;
      if (!p.step_digests.empty() && p.step_digests.back() != p.digest) {
        abort("protocol error: " + member_name(p.component_id) + " progress for step " +
              std::to_string(p.last_completed_step) + " has a last step digest that differs from its digest");
      }
      if (m.heard && p.last_completed_step < m.last_completed_step) {
        if (opt.mode == RunMode::Async) {
          // A restarted member starts over (READY, then the run's current step): async runs
          // take it back; in lock-step a regression is a protocol error.
          events.push_back("member " + member_name(p.component_id) + " restarted (progress from step " +
                           std::to_string(m.last_completed_step) + " to " + std::to_string(p.last_completed_step) + ")");
          lost[p.component_id] = false;
        } else {
          abort("protocol error: " + member_name(p.component_id) + " progress regressed from step " +
                std::to_string(m.last_completed_step) + " to " + std::to_string(p.last_completed_step));
        }
      }
      m.heard = true;
      m.last_completed_step = p.last_completed_step;
      m.state = p.state;
      if (p.state != msg::ProgressState::PROGRESS_READY) note_running(p.component_id);
      if (lost[p.component_id]) {
        lost[p.component_id] = false;
        events.push_back("member " + member_name(p.component_id) + " rejoined at step " +
                         std::to_string(p.last_completed_step));
      }
      m.digest = p.digest;
      m.reason = p.reason;
      progress_stamp_ns[p.component_id] = p.header.stamp_ns;
      last_heard[p.component_id] = Clock::now();
      whereabouts[p.component_id] = {p.host_tag, p.pid};
      reported_alive[p.component_id] = false;
      if (p.state == msg::ProgressState::PROGRESS_ABORT) {
        // What this process was waiting for goes with it: in a stall, the member that notices
        // first is rarely the one whose frame is missing.
        const std::string here = opt.mode == RunMode::Lockstep ? local_waits() : std::string();
        abort("aborted by " + member_name(p.component_id) + ": " + p.reason + (here.empty() ? "" : "; here:" + here));
      }
    });
  }

  /// " NAME at step K waits for WHAT;" for every local component not done (lock-step).
  std::string local_waits() {
    std::string what;
    for (auto& l : locals) {
      if (l->done) continue;
      std::string missing;
      if (!window_open(l->next_k)) {
        missing = "the flow-control window (slowest member behind step " +
                  std::to_string(static_cast<int64_t>(l->next_k) - 1 - static_cast<int64_t>(opt.window_steps)) + ")";
      } else if (inputs_ready(*l, l->next_k, &missing)) {
        missing = "nothing (ready)";
      }
      std::string writers;
      for (const auto& out : l->ports->outputs())
        writers += (writers.empty() ? "" : ", ") + out->topic.substr(out->topic.find('/') + 1) + " " +
                   std::to_string(out->status().matched_readers);
      what += " " + l->member.name + " at step " + std::to_string(l->next_k) + " waits for " + missing +
              " (its writers' matched readers: " + writers + ");";
    }
    return what;
  }

  void note_running(uint32_t id) {
    if (first_running_s.count(id)) return;
    first_running_s[id] = t_steps ? seconds_since(*t_steps) : 0.0;
  }

  bool is_local(uint32_t id) const {
    return std::any_of(locals.begin(), locals.end(), [&](const auto& l) { return l->member.component_id == id; });
  }

  /// A remote member that was heard once and has been silent for longer than the lease has
  /// died or hangs: its DDS liveliness alone would not show a hang, its Progress heartbeat does.
  ///
  /// Lock-step, same machine: silence is not yet loss. On a starved machine every process of a
  /// run can get 1-8 % of a core for seconds (tests/stress/fastdds_stall.py), and a late member
  /// only slows a lock-step run. So a member whose process this one can probe (same boot and
  /// pid namespace, from its Progress) is lost after the lease only if that process has ended
  /// or is stopped; while it exists and may run, the run waits for it, bounded by the stall
  /// timeout (a hang). Members elsewhere, and async runs (where a lost member fails safe and may
  /// rejoin), keep the plain lease.
  void check_silence() {
    const auto now = Clock::now();
    for (auto& [id, m] : members) {
      if (is_local(id) || !m.heard || m.state == msg::ProgressState::PROGRESS_DONE || lost[id]) continue;
      const auto silent = now - last_heard[id];
      if (silent > lease) {
        std::string process_state;
        const Whereabouts w = whereabouts[id];
        if (opt.mode == RunMode::Lockstep && here.host_tag != 0 && w.host_tag == here.host_tag && w.pid > 0) {
          const ProcessState st = probe_process(w.pid);
          if (st == ProcessState::Running) {
            if (!reported_alive[id]) {
              reported_alive[id] = true;
              events.push_back("member " + member_name(id) + " silent for the lease but its process " +
                               std::to_string(w.pid) + " runs: waiting");
            }
            continue;
          }
          process_state = std::string(", its process ") + std::to_string(w.pid) + " " + to_string(st);
        }
        std::ostringstream s;
        s.precision(2);
        s << std::fixed << "member " << member_name(id) << " lost: no progress for "
          << std::chrono::duration<double>(silent).count() << " s (lease "
          << std::chrono::duration<double>(lease).count() << " s" << process_state << ") at step "
          << m.last_completed_step;
        if (opt.mode == RunMode::Async) {
          // Async runs fail safe instead: the consumers of the lost member's streams see them
          // go stale and hold (hover, no commands); a restarted member rejoins.
          lost[id] = true;
          events.push_back(s.str());
        } else {
          abort(s.str());
        }
      }
    }
  }

  /// Files received frames into the component's input slots, checking the protocol.
  void poll_inputs(Local& l) {
    for (auto& [topic, input] : l.ports->topic_inputs()) {
      // Two pointers: the sink fits std::function's small buffer (no allocation per poll).
      const std::pair<Local*, const std::string*> at{&l, &topic};
      input->poll([this, &at](ReceivedFrame&& f) {
        const bool other_run = f.run_id != opt.run_id;
        for (auto& slot : at.first->ports->slots()) {
          if (slot.topic != *at.second) continue;
          if (slot.options.key && *slot.options.key != f.key) continue;
          // Only tandem's own streams carry the run id; an external source cannot know it.
          if (other_run && !(opt.mode == RunMode::Async && slot.options.external)) continue;
          file_frame(*at.first, slot, f);
        }
      });
    }
  }

  void file_frame(Local& l, InputSlot& slot, const ReceivedFrame& f) {
    // Built only for an error message: filing a frame allocates nothing.
    const auto where = [&] {
      return slot.topic + (slot.options.key ? " key " + std::to_string(*slot.options.key) : "") + " step " +
             std::to_string(f.step) + " from " + member_name(f.producer_id);
    };
    if (opt.mode == RunMode::Async) {
      if (slot.options.every_sample) {
        slot.events.push_back(f.sample);
        return;
      }
      // Newest step wins. An external source's header means nothing (arrival order wins), and
      // a stale latest frame gives way to any fresh one: a restarted producer counts again.
      const int64_t now = realtime_ns();
      const bool latest_stale = slot.latest && slot.max_age_ns != transport::kInfiniteNs &&
                                now - slot.latest->stamp_ns > slot.max_age_ns;
      if (!slot.latest || slot.options.external || f.step >= slot.latest->step || latest_stale) {
        slot.latest = f;
        slot.latest_received_ns = now;
      }
      return;
    }
    if (!slot.options.frames.contains(f.step)) {
      abort("protocol error: " + l.member.name + " received " + where() + ", a step its schedule does not contain");
    } else if (f.step < slot.floor) {
      abort("protocol error: " + l.member.name + " received regressed frame " + where());
    } else if (!slot.buffered.emplace(f.step, f)) {
      abort("protocol error: " + l.member.name + " received duplicate frame " + where());
    }
  }

  /// The wait rule's s*: the latest frame of the slot's schedule at or before k - L.
  static std::optional<Step> frame_for(const InputSlot& slot, Step k) {
    return slot.options.frames.latest_at_or_before(static_cast<int64_t>(k) - slot.options.latency_steps);
  }

  static std::string buffered_range(const InputSlot& slot) {
    if (slot.buffered.empty()) return "none";
    return "steps " + std::to_string(slot.buffered.first_step()) + ".." + std::to_string(slot.buffered.last_step()) +
           " (" + std::to_string(slot.buffered.size()) + ")";
  }

  /// The wait rule for iteration k. Fills `missing` with what is not there yet.
  bool inputs_ready(Local& l, Step k, std::string* missing) {
    for (auto& slot : l.ports->slots()) {
      if (!slot.options.needed_at.contains(k)) continue;
      const auto s = frame_for(slot, k);
      if (!s) continue;  // the schedule names no frame yet: the component starts from its configuration
      if (!slot.buffered.count(*s)) {
        if (missing) {
          // What the reader itself knows, so a stall says whether the transport lost the frame.
          const transport::ReaderStatus rs = l.ports->topic_input(slot.topic).status();
          *missing = slot.topic + (slot.options.key ? " key " + std::to_string(*slot.options.key) : "") + " step " +
                     std::to_string(*s) + " (reader: " + std::to_string(rs.matched_writers) + " matched writers, " +
                     std::to_string(rs.samples_lost_total) + " samples lost, " +
                     std::to_string(rs.samples_rejected_total) + " rejected; buffered " + buffered_range(slot) + ")";
        }
        return false;
      }
    }
    return true;
  }

  /// Hands the component the frames of iteration k and drops those no later iteration needs.
  void resolve_inputs(Local& l, Step k) {
    for (auto& slot : l.ports->slots()) {
      if (!slot.options.needed_at.contains(k)) continue;
      const auto s = frame_for(slot, k);
      if (!s) {
        slot.current.reset();
        continue;
      }
      slot.current = slot.buffered.at(*s).sample;
      slot.buffered.erase_before(*s);
      slot.floor = *s;
    }
  }

  void resolve_inputs_async(Local& l) {
    const int64_t now = realtime_ns();
    for (auto& slot : l.ports->slots()) {
      if (slot.options.every_sample) {
        slot.current_events.swap(slot.events);
        slot.events.clear();
        continue;
      }
      if (!slot.latest) {
        slot.current.reset();
        continue;
      }
      // Staleness by the age of the sample's header stamp (B.2.2), beside DDS deadline and
      // liveliness, which the reader status counts.
      const int64_t age = now - slot.latest->stamp_ns;
      const bool fresh = slot.max_age_ns == transport::kInfiniteNs || age <= slot.max_age_ns;
      if (!fresh) ++slot.stale_total;
      slot.current = fresh ? slot.latest->sample : nullptr;
    }
  }

  /// Async start-up: a component acts only on inputs it has received. Until a frame of every
  /// input of tandem's own (external sources may never publish) has arrived, it holds its
  /// initial state: a default value in place of a missing one (a hook at the origin) would
  /// fling the vehicles.
  static bool all_inputs_arrived(Local& l, std::string* missing) {
    for (auto& slot : l.ports->slots()) {
      if (slot.options.external || slot.options.every_sample || slot.latest) continue;
      if (missing) *missing = slot.topic + (slot.options.key ? " key " + std::to_string(*slot.options.key) : "");
      return false;
    }
    return true;
  }

  /// Flow control: nobody starts iteration k before every member has completed k - 1 - W.
  bool window_open(Step k) const {
    const int64_t need = static_cast<int64_t>(k) - 1 - static_cast<int64_t>(opt.window_steps);
    for (const auto& [id, m] : members) {
      if (m.state == msg::ProgressState::PROGRESS_DONE) continue;
      if (m.last_completed_step < need) return false;
    }
    return true;
  }

  std::string not_ready_members() const {
    std::string s;
    for (const auto& [id, m] : members) {
      if (!m.heard) s += (s.empty() ? "" : ", ") + member_name(id);
    }
    return s;
  }

  void step_local(Local& l) {
    const Step k = l.next_k;
    // The wall stamp is for async frames only: lock-step stamps are k * dt.
    l.io->begin(k, false, opt.mode == RunMode::Async ? realtime_ns() : 0);
    l.component->step(*l.io);
    l.last_digest = l.component->digest();
    if (opt.on_digest) opt.on_digest(l.member.component_id, k, l.last_digest);
    ++l.next_k;
    l.done = l.next_k >= opt.steps;
    // RUNNING from the first step on, also in a Progress that goes out before the first batch.
    const bool first = l.state == msg::ProgressState::PROGRESS_READY;
    if (first) l.state = msg::ProgressState::PROGRESS_RUNNING;
    // Lock-step: every P steps, with their digests. Async runs publish at 10 Hz (and at the
    // first step, so that the others learn when the run has started): there Progress only
    // carries liveliness and the latest digest.
    bool due = l.done;
    if (opt.mode == RunMode::Lockstep) {
      l.unpublished_digests.push_back(l.last_digest);
      due = due || l.unpublished_digests.size() >= opt.progress_every_steps;
    } else {
      due = due || first || k % 100 == 0;
    }
    if (due) {
      publish_progress(l, static_cast<int64_t>(k),
                       l.done ? msg::ProgressState::PROGRESS_DONE : msg::ProgressState::PROGRESS_RUNNING);
    }
  }

  RunResult finish(Clock::time_point t0, double step_wall_s) {
    RunResult r;
    r.wall_s = seconds_since(t0);
    uint64_t slowest = opt.steps;
    for (const auto& l : locals) slowest = std::min<uint64_t>(slowest, l->next_k);
    r.realtime_factor = step_wall_s > 0 ? (static_cast<double>(slowest) * 1e-3) / step_wall_s : 0;
    Digest all;
    for (const auto& m : roster) {
      r.members.push_back(members.at(m.component_id));
      all.u64(members.at(m.component_id).digest);
    }
    r.final_digest = all.value();
    if (opt.mode == RunMode::Async) {
      r.startup.held_s = held_s;
      r.startup.t0_realtime_ns = t0_realtime_ns;
      bool all_running = true;
      double latest = 0;
      for (const auto& m : roster) {
        auto it = first_running_s.find(m.component_id);
        if (it == first_running_s.end()) {
          all_running = false;
        } else {
          latest = std::max(latest, it->second);
        }
      }
      if (all_running) r.startup.all_running_after_s = latest;
    }
    r.events = events;
    for (const auto& l : locals) {
      for (const auto& slot : l->ports->slots()) {
        InputStats st;
        st.component = l->member.name;
        st.topic = slot.topic;
        st.key = slot.options.key;
        st.stale_total = slot.stale_total;
        const transport::ReaderStatus rs = l->ports->topic_input(slot.topic).status();
        st.deadline_missed_total = rs.deadline_missed_total;
        st.samples_rejected_total = rs.samples_rejected_total;
        st.samples_lost_total = rs.samples_lost_total;
        r.inputs.push_back(st);
      }
    }
    if (!abort_reason.empty()) {
      r.exit_code = 2;
      r.message = abort_reason;
      for (auto& l : locals) publish_progress(*l, static_cast<int64_t>(l->next_k) - 1, msg::ProgressState::PROGRESS_ABORT, abort_reason);
      // Give the ABORT samples a moment to leave before the writers are destroyed.
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return r;
  }

  /// Lock-step: until every member was heard (the frames pace the run from then on). Async: the
  /// run's clock starts when a member starts, so hearing everyone is not enough: a member that
  /// heard the others late would join "under way" and skip what they ran meanwhile (a Fast DDS
  /// cable process under SCHED_RR heard the last member 0.9 s after the others and started at
  /// step 923 while the helicopters held their initial state). So each process says, in its
  /// READY, that it heard every member (kHeardEveryMember), and starts when every member has
  /// said so or is running already (a restarted member joins a run under way at once).
  void wait_all_ready(Clock::time_point t0) {
    for (;;) {
      const uint64_t gen = participant.notifier().generation();
      poll_progress();
      heartbeat_if_due();
      if (!abort_reason.empty()) return;
      const bool heard_all = std::all_of(members.begin(), members.end(), [](const auto& kv) { return kv.second.heard; });
      if (heard_all && opt.mode == RunMode::Lockstep) return;
      if (heard_all && !heard_every_member) {
        heard_every_member = true;
        for (auto& l : locals) publish_progress(*l, static_cast<int64_t>(l->next_k) - 1, l->state);
      }
      if (heard_all && not_yet_heard_all().empty()) return;
      if (Clock::now() - t0 > opt.start_timeout) {
        const std::string unheard = not_ready_members();
        abort("start: members never became ready within " + std::to_string(opt.start_timeout.count() / 1000) +
              " s: " + (unheard.empty() ? not_yet_heard_all() + " had not heard every member" : unheard));
        return;
      }
      participant.notifier().wait_for(gen, std::chrono::milliseconds(20));
    }
  }

  /// Async start-up: the other processes' members still READY without kHeardEveryMember.
  std::string not_yet_heard_all() const {
    std::string s;
    for (const auto& [id, m] : members)
      if (!is_local(id) && m.state == msg::ProgressState::PROGRESS_READY && m.reason != kHeardEveryMember)
        s += (s.empty() ? "" : ", ") + member_name(id);
    return s;
  }

  void wait_all_done() {
    const auto t0 = Clock::now();
    std::optional<Clock::time_point> done_seen_at;
    for (;;) {
      const uint64_t gen = participant.notifier().generation();
      poll_progress();
      heartbeat_if_due();
      if (!abort_reason.empty()) return;
      // A member lost in an async run (and not back) is not waited for.
      const bool all_done = std::all_of(members.begin(), members.end(), [&](const auto& kv) {
        return kv.second.state == msg::ProgressState::PROGRESS_DONE || lost[kv.first];
      });
      if (all_done) {
        // Linger for half a lease, re-announcing DONE: a member that left at once could take
        // its last, not yet acknowledged DONE sample with it, and the others would count it lost.
        if (!done_seen_at) done_seen_at = Clock::now();
        if (Clock::now() - *done_seen_at > lease / 2) return;
      }
      check_silence();
      if (Clock::now() - t0 > opt.done_timeout) {
        std::string waiting;
        for (const auto& [id, m] : members)
          if (m.state != msg::ProgressState::PROGRESS_DONE) waiting += (waiting.empty() ? "" : ", ") + member_name(id);
        abort("end: members did not finish within " + std::to_string(opt.done_timeout.count() / 1000) + " s: " + waiting);
        return;
      }
      participant.notifier().wait_for(gen, std::chrono::milliseconds(20));
    }
  }

  RunResult run_lockstep(Clock::time_point t0) {
    wait_all_ready(t0);
    if (!abort_reason.empty()) return finish(t0, 0);
    const auto t_steps = Clock::now();
    auto last_progress = Clock::now();
    auto last_report = Clock::now();
    while (abort_reason.empty() &&
           std::any_of(locals.begin(), locals.end(), [](const auto& l) { return !l->done; })) {
      const uint64_t gen = participant.notifier().generation();
      poll_progress();
      bool progressed = false;
      for (auto& l : locals) {
        if (!abort_reason.empty()) break;
        poll_inputs(*l);
        // Step as far as the inputs and the window allow before polling the others again.
        while (!l->done && abort_reason.empty() && window_open(l->next_k) && inputs_ready(*l, l->next_k, nullptr)) {
          resolve_inputs(*l, l->next_k);
          step_local(*l);
          // Our own progress counts for the window at once.
          auto& me = members.at(l->member.component_id);
          me.heard = true;
          me.last_completed_step = static_cast<int64_t>(l->next_k) - 1;
          me.digest = l->last_digest;
          me.state = l->state;
          progressed = true;
          poll_inputs(*l);
        }
      }
      const auto now = Clock::now();
      if (progressed) {
        last_progress = now;
        if (opt.on_progress && now - last_report > std::chrono::milliseconds(500)) {
          last_report = now;
          opt.on_progress(slowest_local(), opt.steps, seconds_since(t_steps));
        }
        continue;
      }
      if (now - last_progress >= kProgressIdle) publish_unpublished();
      check_silence();
      heartbeat_if_due();
      if (now - last_progress > opt.stall_timeout) {
        abort("stalled for " + std::to_string(opt.stall_timeout.count() / 1000) + " s:" + local_waits());
        break;
      }
      participant.notifier().wait_for(gen, has_unpublished() ? kProgressIdle : std::chrono::milliseconds(20));
    }
    const double step_wall = seconds_since(t_steps);
    if (abort_reason.empty()) {
      if (opt.on_progress) opt.on_progress(slowest_local(), opt.steps, step_wall);
      wait_all_done();
    }
    return finish(t0, step_wall);
  }

  RunResult run_async(Clock::time_point t0) {
    wait_all_ready(t0);
    if (!abort_reason.empty()) return finish(t0, 0);
    poll_progress();
    const double rtf = std::max(1e-6, opt.realtime_factor);
    // A process that joins a run already under way (a restarted component) starts at the
    // run's current step, not at 0: the others' Progress says where the run was when they
    // published it (every 100 steps), and its stamp how long ago that was. (Without the stamp
    // a restarted member ran up to 100 steps behind the others for the rest of the run.)
    Step k_join = 0;
    const int64_t now_ns = realtime_ns();
    for (const auto& [id, m] : members) {
      if (is_local(id) || m.state != msg::ProgressState::PROGRESS_RUNNING || m.last_completed_step < 0) continue;
      const int64_t since_ns = std::max<int64_t>(0, now_ns - progress_stamp_ns[id]);
      k_join = std::max<Step>(k_join, static_cast<Step>(m.last_completed_step + 1) +
                                          static_cast<Step>(static_cast<double>(since_ns) * rtf / kStepNs));
    }
    k_join = std::min<Step>(k_join, opt.steps);
    if (k_join > 0) events.push_back("joined a run under way at step " + std::to_string(k_join));
    const auto t_steps_now = Clock::now();
    t_steps = t_steps_now;
    const auto t_steps_origin = t_steps_now - std::chrono::nanoseconds(static_cast<int64_t>(static_cast<double>(k_join) * kStepNs / rtf));
    t0_realtime_ns = realtime_ns() - static_cast<int64_t>(static_cast<double>(k_join) * kStepNs / rtf);
    first_running_s.clear();
    for (const auto& [id, m] : members)
      if (!is_local(id) && m.state != msg::ProgressState::PROGRESS_READY) note_running(id);
    auto last_report = Clock::now();
    for (Step k = k_join; k < opt.steps && abort_reason.empty(); ++k) {
      const auto due = t_steps_origin + std::chrono::nanoseconds(static_cast<int64_t>(static_cast<double>(k) * kStepNs / rtf));
      std::this_thread::sleep_until(due);
      poll_progress();
      check_silence();
      for (auto& l : locals) {
        poll_inputs(*l);
        if (!l->started) {
          if (!all_inputs_arrived(*l, nullptr)) {
            // Holding: the step-0 frames again, every 5 ms, for readers that matched late.
            const auto now = Clock::now();
            if (now - l->last_republish >= std::chrono::milliseconds(5)) {
              l->last_republish = now;
              const int64_t stamp = realtime_ns();
              for (auto& out : l->ports->outputs()) out->republish_initial(stamp);
            }
            if (Clock::now() - t_steps_now > opt.start_timeout) {
              std::string missing;
              all_inputs_arrived(*l, &missing);
              abort("start: " + l->member.name + " never received " + missing + " within " +
                    std::to_string(opt.start_timeout.count() / 1000) + " s");
            }
            continue;
          }
          l->started = true;
          held_s[l->member.component_id] = seconds_since(t_steps_now);
          note_running(l->member.component_id);
        }
        resolve_inputs_async(*l);
        l->next_k = k;
        step_local(*l);
      }
      heartbeat_if_due();
      if (opt.on_progress && Clock::now() - last_report > std::chrono::milliseconds(500)) {
        last_report = Clock::now();
        opt.on_progress(k + 1, opt.steps, seconds_since(t_steps_now));
      }
    }
    const double step_wall = seconds_since(t_steps_now);
    if (abort_reason.empty()) {
      if (opt.on_progress) opt.on_progress(opt.steps, opt.steps, step_wall);
      for (auto& l : locals) {
        l->next_k = opt.steps;
        if (l->state != msg::ProgressState::PROGRESS_DONE)
          publish_progress(*l, static_cast<int64_t>(l->next_k) - 1, msg::ProgressState::PROGRESS_DONE);
        members.at(l->member.component_id).state = msg::ProgressState::PROGRESS_DONE;
      }
      wait_all_done();
    }
    return finish(t0, step_wall);
  }

  Step slowest_local() const {
    Step s = opt.steps;
    for (const auto& l : locals) s = std::min<Step>(s, l->next_k);
    return s;
  }
};

Executor::Executor(transport::Participant& participant, QosResolver qos, std::vector<RosterMember> roster,
                   RunOptions options)
    : impl_(std::make_unique<Impl>(participant, std::move(qos), std::move(roster), std::move(options))) {
  const uint32_t p = impl_->opt.progress_every_steps;
  if (p < 1 || p > kMaxStepDigests)
    throw RunError("progress_every_steps " + std::to_string(p) + " is outside [1, " + std::to_string(kMaxStepDigests) + "]");
}

Executor::~Executor() = default;

void Executor::add(const RosterMember& member, std::unique_ptr<Component> component) {
  if (!impl_->members.count(member.component_id)) {
    throw RunError("component " + member.name + " (id " + std::to_string(member.component_id) +
                   ") is not in the run's roster");
  }
  auto l = std::make_unique<Local>();
  l->member = member;
  l->component = std::move(component);
  l->ports = std::make_unique<PortSet>(impl_->participant, impl_->qos, impl_->opt.mode);
  l->io = std::make_unique<StepIO>(*l->ports, member.component_id, impl_->opt.run_id, impl_->opt.mode);
  l->progress = impl_->participant.create_writer<msg::Progress>(kProgressTopic, impl_->qos(kProgressTopic));
  impl_->locals.push_back(std::move(l));
}

Component* Executor::component(uint32_t component_id) {
  for (auto& l : impl_->locals)
    if (l->member.component_id == component_id) return l->component.get();
  return nullptr;
}

const PortSet* Executor::ports(uint32_t component_id) const {
  for (const auto& l : impl_->locals)
    if (l->member.component_id == component_id) return l->ports.get();
  return nullptr;
}

RunResult Executor::run() {
  const auto t0 = Clock::now();
  Impl& im = *impl_;
  // Every local component creates its entities first, then publishes its step-0 frames and
  // READY: transient-local frames reach readers that match later (dds-runtime.md A.2.2).
  for (auto& l : im.locals) l->component->declare_ports(*l->ports);
  for (auto& l : im.locals) {
    l->io->begin(0, true, realtime_ns());
    l->component->initialize(*l->io);
    l->last_digest = l->component->digest();
    im.publish_progress(*l, -1, msg::ProgressState::PROGRESS_READY);
    auto& me = im.members.at(l->member.component_id);
    me.heard = true;
    me.last_completed_step = -1;
    me.digest = l->last_digest;
  }
  return im.opt.mode == RunMode::Lockstep ? im.run_lockstep(t0) : im.run_async(t0);
}

}  // namespace tandem::runtime
