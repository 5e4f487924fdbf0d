#include "tandem/runtime/async_executor.hpp"

#include <algorithm>
#include <thread>

#include "tandem/transport/wall_clock.hpp"

namespace tandem::runtime {

namespace {

/// [ns] wall time of `steps` simulated steps at real-time factor `rtf`.
int64_t wall_ns_of(Step steps, double rtf) { return static_cast<int64_t>(static_cast<double>(steps) * kStepNs / rtf); }

}  // namespace

AsyncExecutor::AsyncExecutor(transport::Participant& participant, QosResolver qos, std::vector<RosterMember> roster,
                             RunOptions options)
    : Executor(participant, std::move(qos), std::move(roster), std::move(options)) {}

void AsyncExecutor::bind(std::size_t hosted) {
  inputs_.resize(hosted_.size());
  startup_.resize(hosted_.size());
  inputs_[hosted].assign(hosted_[hosted].ports->inputs().size(), Input{});
}

double AsyncExecutor::run_steps(Clock::time_point t0) {
  if (!wait_all_heard_everyone(t0)) return 0;
  membership_.poll();
  const double rtf = std::max(1e-6, opt_.realtime_factor);
  const Step k_join = join_step();
  if (k_join > 0) membership_changes_.push_back("joined a run under way at step " + std::to_string(k_join));
  const auto t_start = Clock::now();
  t_steps_ = t_start;
  const auto t_origin = t_start - std::chrono::nanoseconds(wall_ns_of(k_join, rtf));
  t0_realtime_ns_ = transport::realtime_ns() - wall_ns_of(k_join, rtf);
  first_running_s_.clear();
  for (const auto& [id, m] : membership_.members())
    if (!m.local && m.status.state != msg::ProgressState::PROGRESS_READY) note_running(id);
  auto last_report = Clock::now();
  for (Step k = k_join; k < opt_.steps && !membership_.aborted(); ++k) {
    std::this_thread::sleep_until(t_origin + std::chrono::nanoseconds(wall_ns_of(k, rtf)));
    membership_.poll();
    membership_.check_silence();
    for (std::size_t i = 0; i < hosted_.size(); ++i) step_or_hold(i, k, t_start);
    membership_.heartbeat_if_due();
    if (opt_.on_progress && Clock::now() - last_report > std::chrono::milliseconds(500)) {
      last_report = Clock::now();
      opt_.on_progress(k + 1, opt_.steps, seconds_since(t_start));
    }
  }
  const double step_wall_s = seconds_since(t_start);
  if (membership_.aborted()) return step_wall_s;
  if (opt_.on_progress) opt_.on_progress(opt_.steps, opt_.steps, step_wall_s);
  for (auto& h : hosted_) {
    h.next_k = opt_.steps;
    LocalProgress& l = *h.progress;
    if (l.state != msg::ProgressState::PROGRESS_DONE) {
      l.last_step = static_cast<int64_t>(opt_.steps) - 1;
      l.state = msg::ProgressState::PROGRESS_DONE;
      membership_.publish(l);
    }
    membership_.member(l.member.component_id).status.state = msg::ProgressState::PROGRESS_DONE;
  }
  membership_.wait_all_done(opt_.done_timeout);
  return step_wall_s;
}

void AsyncExecutor::step_or_hold(std::size_t hosted, Step k, Clock::time_point t_start) {
  Hosted& h = hosted_[hosted];
  Startup& s = startup_[hosted];
  poll_inputs(hosted);
  if (!s.started) {
    if (!all_inputs_arrived(hosted, nullptr)) {
      // Holding: the step-0 frames again, every 5 ms, for readers that matched late.
      const auto now = Clock::now();
      if (now - s.last_republish >= std::chrono::milliseconds(5)) {
        s.last_republish = now;
        const int64_t stamp = transport::realtime_ns();
        for (auto& out : h.ports->outputs()) out->republish_initial(stamp);
      }
      if (Clock::now() - t_start > opt_.start_timeout) {
        std::string missing;
        all_inputs_arrived(hosted, &missing);
        membership_.abort("start: " + h.member().name + " never received " + missing + " within " +
                          std::to_string(opt_.start_timeout.count() / 1000) + " s");
      }
      return;
    }
    s.started = true;
    held_s_[h.member().component_id] = seconds_since(t_start);
    note_running(h.member().component_id);
  }
  resolve_inputs(hosted);
  h.next_k = k;
  // Progress at kProgressRateHz, and at the first step, so that the others learn when the run
  // has started: here it carries only liveliness and the latest digest.
  step(h, transport::realtime_ns(), [](Hosted& stepped, bool first) {
    return first || Schedule::at_rate(kProgressRateHz).contains(stepped.next_k - 1);
  });
}

bool AsyncExecutor::wait_all_heard_everyone(Clock::time_point t0) {
  const auto heard = [](const MemberRecord& m) { return m.status.heard; };
  const auto ready = [&] {
    const bool heard_all = membership_.all(heard);
    if (heard_all && !heard_every_member_) {
      heard_every_member_ = true;
      for (auto& l : membership_.locals()) l.ready_reason = kHeardEveryMember;
      membership_.publish_all();
    }
    return heard_all && not_yet_heard_everyone().empty();
  };
  if (membership_.wait_until(ready, t0 + opt_.start_timeout, false) == Membership::Wait::TimedOut) {
    const std::string unheard = membership_.names_where([&](const MemberRecord& m) { return !heard(m); });
    membership_.abort("start: members never became ready within " + std::to_string(opt_.start_timeout.count() / 1000) +
                      " s: " + (unheard.empty() ? not_yet_heard_everyone() + " had not heard every member" : unheard));
  }
  return !membership_.aborted();
}

std::string AsyncExecutor::not_yet_heard_everyone() const {
  return membership_.names_where([](const MemberRecord& m) {
    return !m.local && m.status.state == msg::ProgressState::PROGRESS_READY && m.status.reason != kHeardEveryMember;
  });
}

Step AsyncExecutor::join_step() const {
  // A process that joins a run already under way (a restarted component) starts at the run's
  // current step, not at 0: the others' Progress says where the run was when they published
  // it, and its stamp how long ago that was.
  const double rtf = std::max(1e-6, opt_.realtime_factor);
  Step k_join = 0;
  const int64_t now_ns = transport::realtime_ns();
  for (const auto& [id, m] : membership_.members()) {
    if (m.local || m.status.state != msg::ProgressState::PROGRESS_RUNNING || m.status.last_completed_step < 0) continue;
    const int64_t since_ns = std::max<int64_t>(0, now_ns - m.last_stamp_ns);
    k_join = std::max<Step>(k_join, static_cast<Step>(m.status.last_completed_step + 1) +
                                        static_cast<Step>(static_cast<double>(since_ns) * rtf / kStepNs));
  }
  return std::min<Step>(k_join, opt_.steps);
}

void AsyncExecutor::file(std::size_t hosted, std::size_t input, const ReceivedFrame& f) {
  const InputDecl& d = hosted_[hosted].ports->inputs()[input];
  Input& in = inputs_[hosted][input];
  if (d.options.every_sample) {
    in.events.push_back(f.sample);
    return;
  }
  // Newest step wins. An external source's header means nothing (arrival order wins), and a
  // stale latest frame gives way to any fresh one: a restarted producer counts again.
  const int64_t now = transport::realtime_ns();
  const bool latest_stale =
      in.latest && d.max_age_ns != transport::kInfiniteNs && now - in.latest->stamp_ns > d.max_age_ns;
  if (!in.latest || d.options.external || f.step >= in.latest->step || latest_stale) in.latest = f;
}

bool AsyncExecutor::all_inputs_arrived(std::size_t hosted, std::string* missing) const {
  const auto& decls = hosted_[hosted].ports->inputs();
  for (std::size_t i = 0; i < decls.size(); ++i) {
    const InputDecl& d = decls[i];
    if (d.options.external || d.options.every_sample || inputs_[hosted][i].latest) continue;
    if (missing) *missing = d.name();
    return false;
  }
  return true;
}

void AsyncExecutor::resolve_inputs(std::size_t hosted) {
  StepIO& io = *hosted_[hosted].io;
  const auto& decls = hosted_[hosted].ports->inputs();
  const int64_t now = transport::realtime_ns();
  for (std::size_t i = 0; i < decls.size(); ++i) {
    const InputDecl& d = decls[i];
    Input& in = inputs_[hosted][i];
    if (d.options.every_sample) {
      io.current_events(i).swap(in.events);
      in.events.clear();
      continue;
    }
    if (!in.latest) {
      io.current(i).reset();
      continue;
    }
    // Staleness by the age of the sample's header stamp (dds-runtime.md B.2.2), beside DDS
    // deadline and liveliness, which the reader status counts.
    const bool fresh = d.max_age_ns == transport::kInfiniteNs || now - in.latest->stamp_ns <= d.max_age_ns;
    if (!fresh) ++in.stale_total;
    io.current(i) = fresh ? in.latest->sample : nullptr;
  }
}

void AsyncExecutor::note_running(uint32_t id) {
  if (first_running_s_.count(id)) return;
  first_running_s_[id] = t_steps_ ? seconds_since(*t_steps_) : 0.0;
}

void AsyncExecutor::regressed(uint32_t id, int64_t from, int64_t to) {
  // A restarted member starts over (READY, then the run's current step): the run takes it back.
  membership_changes_.push_back("member " + membership_.name(id) + " restarted (progress from step " +
                                std::to_string(from) + " to " + std::to_string(to) + ")");
  membership_.member(id).lost = false;
}

void AsyncExecutor::heard(uint32_t id, bool was_lost) {
  const MemberStatus& m = membership_.member(id).status;
  if (m.state != msg::ProgressState::PROGRESS_READY) note_running(id);
  if (was_lost) membership_changes_.push_back("member " + membership_.name(id) + " rejoined at step " +
                                              std::to_string(m.last_completed_step));
}

/// A lost member fails safe instead of aborting the run: the consumers of its streams see them
/// go stale and hold (hover, no commands); a restarted member rejoins.
void AsyncExecutor::silent(uint32_t id, std::chrono::nanoseconds silent_for) {
  membership_.member(id).lost = true;
  membership_changes_.push_back(membership_.lost_text(id, silent_for, ""));
}

void AsyncExecutor::fill_result(RunResult& r) const {
  r.membership_changes = membership_changes_;
  r.startup.held_s = held_s_;
  r.startup.t0_realtime_ns = t0_realtime_ns_;
  double latest = 0;
  for (const auto& m : roster_) {
    auto it = first_running_s_.find(m.component_id);
    if (it == first_running_s_.end()) return;
    latest = std::max(latest, it->second);
  }
  r.startup.all_running_after_s = latest;
}

}  // namespace tandem::runtime
