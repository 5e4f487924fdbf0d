#include "tandem/runtime/lockstep_executor.hpp"

#include <algorithm>

#include "tandem/runtime/process_probe.hpp"

namespace tandem::runtime {

namespace {

/// The wait rule's s*: the latest frame of the input's schedule at or before k - L.
std::optional<Step> frame_for(const InputDecl& d, Step k) {
  return d.options.frames.latest_at_or_before(static_cast<int64_t>(k) - d.options.latency_steps);
}

std::string buffered_range(const FrameBuffer& b) {
  if (b.empty()) return "none";
  return "steps " + std::to_string(b.first_step()) + ".." + std::to_string(b.last_step()) + " (" +
         std::to_string(b.size()) + ")";
}

}  // namespace

LockstepExecutor::LockstepExecutor(transport::Participant& participant, QosResolver qos,
                                   std::vector<RosterMember> roster, RunOptions options)
    : Executor(participant, std::move(qos), std::move(roster), std::move(options)) {
  const uint32_t p = opt_.progress_every_steps;
  if (p < 1 || p > kMaxStepDigests)
    throw RunError("progress_every_steps " + std::to_string(p) + " is outside [1, " + std::to_string(kMaxStepDigests) + "]");
}

void LockstepExecutor::bind(std::size_t hosted) {
  inputs_.resize(hosted_.size());
  inputs_[hosted].assign(hosted_[hosted].ports->inputs().size(), Input{});
}

double LockstepExecutor::run_steps(Clock::time_point t0) {
  // The start barrier: every member heard; from then on the frames pace the run.
  const auto heard_all = [&] { return membership_.all([](const MemberRecord& m) { return m.status.heard; }); };
  if (membership_.wait_until(heard_all, t0 + opt_.start_timeout, false) == Membership::Wait::TimedOut) {
    membership_.abort("start: members never became ready within " + std::to_string(opt_.start_timeout.count() / 1000) +
                      " s: " + membership_.names_where([](const MemberRecord& m) { return !m.status.heard; }));
  }
  if (membership_.aborted()) return 0;
  const auto t_steps = Clock::now();
  auto last_progress = Clock::now();
  auto last_report = Clock::now();
  while (!membership_.aborted() && std::any_of(hosted_.begin(), hosted_.end(), [](const Hosted& h) { return !h.done; })) {
    const uint64_t gen = membership_.notifier().generation();
    membership_.poll();
    bool progressed = false;
    for (std::size_t i = 0; i < hosted_.size() && !membership_.aborted(); ++i) progressed = step_while_ready(i) || progressed;
    // The end of a round of steps: what a batching participant held goes out together.
    participant_.flush_writes();
    const auto now = Clock::now();
    if (progressed) {
      last_progress = now;
      if (opt_.on_progress && now - last_report > std::chrono::milliseconds(500)) {
        last_report = now;
        opt_.on_progress(slowest_local(), opt_.steps, seconds_since(t_steps));
      }
      continue;
    }
    if (now - last_progress >= kProgressIdle) publish_unpublished();
    membership_.check_silence();
    membership_.heartbeat_if_due();
    if (now - last_progress > opt_.stall_timeout) {
      membership_.abort("stalled for " + std::to_string(opt_.stall_timeout.count() / 1000) + " s:" + local_waits());
      break;
    }
    membership_.notifier().wait_for(gen, has_unpublished() ? std::chrono::milliseconds(kProgressIdle)
                                                           : std::chrono::milliseconds(20));
  }
  const double step_wall_s = seconds_since(t_steps);
  if (!membership_.aborted()) {
    if (opt_.on_progress) opt_.on_progress(slowest_local(), opt_.steps, step_wall_s);
    membership_.wait_all_done(opt_.done_timeout);
  }
  return step_wall_s;
}

bool LockstepExecutor::step_while_ready(std::size_t hosted) {
  Hosted& h = hosted_[hosted];
  bool stepped = false;
  poll_inputs(hosted);
  // Step as far as the inputs and the window allow before polling the others again.
  while (!h.done && !membership_.aborted() && window_open(h.next_k) && inputs_ready(hosted, h.next_k, nullptr)) {
    resolve_inputs(hosted, h.next_k);
    step(h, 0, [&](Hosted& s, bool) {
      s.progress->unpublished_digests.push_back(s.progress->digest);
      return s.progress->unpublished_digests.size() >= opt_.progress_every_steps;
    });
    // Own progress counts for the window at once.
    membership_.note_local(*h.progress);
    stepped = true;
    poll_inputs(hosted);
  }
  return stepped;
}

void LockstepExecutor::file(std::size_t hosted, std::size_t input, const ReceivedFrame& f) {
  const InputDecl& d = hosted_[hosted].ports->inputs()[input];
  Input& in = inputs_[hosted][input];
  // Built only for an error message: filing a frame allocates nothing.
  const auto where = [&] {
    return d.name() + " step " + std::to_string(f.step) + " from " + membership_.name(f.producer_id);
  };
  const std::string& me = hosted_[hosted].member().name;
  if (!d.options.frames.contains(f.step)) {
    membership_.abort("protocol error: " + me + " received " + where() + ", a step its schedule does not contain");
  } else if (f.step < in.floor) {
    membership_.abort("protocol error: " + me + " received regressed frame " + where());
  } else if (!in.buffered.emplace(f.step, f)) {
    membership_.abort("protocol error: " + me + " received duplicate frame " + where());
  }
}

bool LockstepExecutor::inputs_ready(std::size_t hosted, Step k, std::string* missing) {
  const PortSet& ports = *hosted_[hosted].ports;
  const auto& decls = ports.inputs();
  for (std::size_t i = 0; i < decls.size(); ++i) {
    const InputDecl& d = decls[i];
    if (!d.options.needed_at.contains(k)) continue;
    const auto s = frame_for(d, k);
    if (!s) continue;  // the schedule names no frame yet: the component starts from its configuration
    const FrameBuffer& b = inputs_[hosted][i].buffered;
    if (b.contains(*s)) continue;
    if (missing) {
      // What the reader itself knows, so a stall says whether the transport lost the frame.
      const transport::ReaderStatus rs = hosted_[hosted].ports->topic_input(d.topic).status();
      *missing = d.name() + " step " + std::to_string(*s) + " (reader: " +
                 std::to_string(rs.matched_writers) + " matched writers, " + std::to_string(rs.samples_lost_total) +
                 " samples lost, " + std::to_string(rs.samples_rejected_total) + " rejected; buffered " +
                 buffered_range(b) + ")";
    }
    return false;
  }
  return true;
}

void LockstepExecutor::resolve_inputs(std::size_t hosted, Step k) {
  Hosted& h = hosted_[hosted];
  const auto& decls = h.ports->inputs();
  for (std::size_t i = 0; i < decls.size(); ++i) {
    if (!decls[i].options.needed_at.contains(k)) continue;
    const auto s = frame_for(decls[i], k);
    if (!s) {
      h.io->current(i).reset();
      continue;
    }
    Input& in = inputs_[hosted][i];
    h.io->current(i) = in.buffered.at(*s).sample;
    in.buffered.erase_before(*s);
    in.floor = *s;
  }
}

bool LockstepExecutor::window_open(Step k) const {
  const int64_t need = static_cast<int64_t>(k) - 1 - static_cast<int64_t>(opt_.window_steps);
  return membership_.all([&](const MemberRecord& m) {
    return m.status.state == msg::ProgressState::PROGRESS_DONE || m.status.last_completed_step >= need;
  });
}

void LockstepExecutor::publish_unpublished() {
  for (auto& l : membership_.locals())
    if (!l.unpublished_digests.empty()) membership_.publish(l);
}

bool LockstepExecutor::has_unpublished() const {
  return std::any_of(hosted_.begin(), hosted_.end(), [](const Hosted& h) { return !h.progress->unpublished_digests.empty(); });
}

std::string LockstepExecutor::local_waits() {
  std::string what;
  for (std::size_t i = 0; i < hosted_.size(); ++i) {
    Hosted& h = hosted_[i];
    if (h.done) continue;
    std::string missing;
    if (!window_open(h.next_k)) {
      missing = "the flow-control window (slowest member behind step " +
                std::to_string(static_cast<int64_t>(h.next_k) - 1 - static_cast<int64_t>(opt_.window_steps)) + ")";
    } else if (inputs_ready(i, h.next_k, &missing)) {
      missing = "nothing (ready)";
    }
    std::string writers;
    for (const auto& out : h.ports->outputs())
      writers += (writers.empty() ? "" : ", ") + out->topic.substr(out->topic.find('/') + 1) + " " +
                 std::to_string(out->status().matched_readers);
    what += " " + h.member().name + " at step " + std::to_string(h.next_k) + " waits for " + missing +
            " (its writers' matched readers: " + writers + ");";
  }
  return what;
}

void LockstepExecutor::regressed(uint32_t id, int64_t from, int64_t to) {
  membership_.abort("protocol error: " + membership_.name(id) + " progress regressed from step " + std::to_string(from) +
                    " to " + std::to_string(to));
}

void LockstepExecutor::heard(uint32_t id, bool /*was_lost*/) { reported_late_[id] = false; }

/// Silence is not yet loss on the same machine: on a starved machine every process of a run can
/// get a few percent of a core for seconds, and a late member only slows a lock-step run. So a
/// member whose process this one can probe (same boot and pid namespace, from its Progress) is
/// lost after the lease only if that process has ended or is stopped; while it exists and may
/// run, the run waits for it, bounded by the stall timeout (a hang). Members elsewhere keep the
/// plain lease: their DDS liveliness alone would not show a hang, their Progress heartbeat does.
void LockstepExecutor::silent(uint32_t id, std::chrono::nanoseconds silent_for) {
  std::string process_state;
  const Whereabouts& w = membership_.member(id).where;
  const Whereabouts& here = membership_.here();
  if (here.host_tag != 0 && w.host_tag == here.host_tag && w.pid > 0) {
    const ProcessState st = probe_process(w.pid);
    if (st == ProcessState::Running) {
      if (!reported_late_[id]) {
        reported_late_[id] = true;
        late_members_.push_back("member " + membership_.name(id) + " silent for the lease but its process " +
                                std::to_string(w.pid) + " runs: waiting");
      }
      return;
    }
    process_state = std::string(", its process ") + std::to_string(w.pid) + " " + to_string(st);
  }
  membership_.abort(membership_.lost_text(id, silent_for, process_state));
}

std::string LockstepExecutor::abort_context() { return local_waits(); }

void LockstepExecutor::fill_result(RunResult& r) const { r.late_members = late_members_; }

}  // namespace tandem::runtime
