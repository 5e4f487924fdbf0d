#include "tandem/runtime/executor.hpp"

#include <algorithm>
#include <thread>

#include "tandem/runtime/async_executor.hpp"
#include "tandem/runtime/lockstep_executor.hpp"
#include "tandem/transport/wall_clock.hpp"

namespace tandem::runtime {

Executor::Executor(transport::Participant& participant, QosResolver qos, std::vector<RosterMember> roster,
                   RunOptions options)
    : participant_(participant),
      qos_(std::move(qos)),
      roster_(std::move(roster)),
      opt_(std::move(options)),
      membership_(participant_, qos_, roster_, opt_.run_id, opt_.mode == RunMode::Async, *this) {}

Executor::~Executor() = default;

void Executor::add(const RosterMember& member, std::unique_ptr<Component> component) {
  if (!membership_.has(member.component_id)) {
    throw RunError("component " + member.name + " (id " + std::to_string(member.component_id) +
                   ") is not in the run's roster");
  }
  Hosted h;
  h.component = std::move(component);
  h.ports = std::make_unique<PortSet>(participant_, qos_, opt_.mode);
  h.io = std::make_unique<StepIO>(*h.ports, member.component_id, opt_.run_id, opt_.mode);
  h.progress = &membership_.add_local(member);
  hosted_.push_back(std::move(h));
}

RunResult Executor::run() {
  const auto t0 = Clock::now();
  // Every local component creates its entities first, then publishes its step-0 frames and
  // READY: transient-local frames reach readers that match later (dds-runtime.md A.2.2).
  for (auto& h : hosted_) h.component->declare_ports(*h.ports);
  for (std::size_t i = 0; i < hosted_.size(); ++i) {
    hosted_[i].io->bind_inputs();
    bind(i);
  }
  for (auto& h : hosted_) {
    h.io->begin(0, true, transport::realtime_ns());
    h.component->initialize(*h.io);
    LocalProgress& l = *h.progress;
    l.digest = h.component->digest();
    membership_.publish(l);
    membership_.note_local(l);
  }
  const double step_wall_s = run_steps(t0);
  return finish(t0, step_wall_s);
}

void Executor::step(Hosted& h, int64_t wall_stamp_ns, const std::function<bool(Hosted&, bool)>& publish_due) {
  LocalProgress& l = *h.progress;
  const Step k = h.next_k;
  h.io->begin(k, false, wall_stamp_ns);
  h.component->step(*h.io);
  l.digest = h.component->digest();
  if (opt_.on_digest) opt_.on_digest(l.member.component_id, k, l.digest);
  ++h.next_k;
  h.done = h.next_k >= opt_.steps;
  l.last_step = static_cast<int64_t>(k);
  // RUNNING from the first step on, also in a Progress that goes out before the first batch.
  const bool first = l.state == msg::ProgressState::PROGRESS_READY;
  if (first) l.state = msg::ProgressState::PROGRESS_RUNNING;
  const bool due = publish_due(h, first);
  if (due || h.done) {
    l.state = h.done ? msg::ProgressState::PROGRESS_DONE : msg::ProgressState::PROGRESS_RUNNING;
    membership_.publish(l);
  }
}

void Executor::poll_inputs(std::size_t hosted) {
  Hosted& h = hosted_[hosted];
  const auto& topics = h.ports->topic_inputs();
  if (h.inputs_of_topic.size() != topics.size() || h.inputs_indexed != h.ports->inputs().size()) {
    // First poll, or a topic or input added since (a tap).
    h.inputs_of_topic.assign(topics.size(), {});
    h.inputs_indexed = h.ports->inputs().size();
    for (std::size_t t = 0; t < topics.size(); ++t)
      for (std::size_t i = 0; i < h.ports->inputs().size(); ++i)
        if (h.ports->inputs()[i].topic == topics[t].first) h.inputs_of_topic[t].push_back(i);
  }
  for (std::size_t t = 0; t < topics.size(); ++t) {
    // Two words: the sink fits std::function's small buffer (no allocation per poll).
    const std::pair<std::size_t, const std::vector<std::size_t>*> at{hosted, &h.inputs_of_topic[t]};
    topics[t].second->poll([this, &at](ReceivedFrame&& f) {
      const auto& decls = hosted_[at.first].ports->inputs();
      for (const std::size_t i : *at.second) {
        const InputDecl& d = decls[i];
        if (d.options.key && *d.options.key != f.key) continue;
        // Only tandem's own streams carry the run id; an external source cannot know it.
        if (f.run_id != opt_.run_id && !takes_foreign_samples(d)) continue;
        file(at.first, i, f);
      }
    });
  }
}

Step Executor::slowest_local() const {
  Step s = opt_.steps;
  for (const auto& h : hosted_) s = std::min<Step>(s, h.next_k);
  return s;
}

RunResult Executor::finish(Clock::time_point t0, double step_wall_s) {
  RunResult r;
  r.wall_s = seconds_since(t0);
  r.realtime_factor = step_wall_s > 0 ? (static_cast<double>(slowest_local()) * 1e-3) / step_wall_s : 0;
  r.members = membership_.statuses();
  r.final_digest = membership_.final_digest();
  fill_result(r);
  for (std::size_t hi = 0; hi < hosted_.size(); ++hi) {
    const Hosted& h = hosted_[hi];
    const auto& decls = h.ports->inputs();
    for (std::size_t i = 0; i < decls.size(); ++i) {
      const transport::ReaderStatus rs = h.ports->topic_input(decls[i].topic).status();
      r.inputs.push_back({.component = h.member().name,
                          .topic = decls[i].topic,
                          .key = decls[i].options.key,
                          .stale_total = stale_total(hi, i),
                          .deadline_missed_total = rs.deadline_missed_total,
                          .samples_rejected_total = rs.samples_rejected_total,
                          .samples_lost_total = rs.samples_lost_total});
    }
    for (const auto& out : h.ports->outputs())
      for (const auto& [key, n] : out->written) r.written[{out->topic, key}] += n;
  }
  if (membership_.aborted()) {
    r.status = RunStatus::Aborted;
    r.message = membership_.abort_reason();
    for (auto& l : membership_.locals()) {
      l.state = msg::ProgressState::PROGRESS_ABORT;
      membership_.publish(l, r.message);
    }
    // Give the ABORT samples a moment to leave before the writers are destroyed.
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  const bool whole_run_here = membership_.all([](const MemberRecord& m) { return m.local; });
  for (auto& h : hosted_) r.end_reports.push_back({h.member().name, h.component->end_run(RunEnd{r, whole_run_here})});
  return r;
}

std::unique_ptr<Executor> make_executor(transport::Participant& participant, QosResolver qos,
                                        std::vector<RosterMember> roster, RunOptions options) {
  if (options.mode == RunMode::Lockstep)
    return std::make_unique<LockstepExecutor>(participant, std::move(qos), std::move(roster), std::move(options));
  return std::make_unique<AsyncExecutor>(participant, std::move(qos), std::move(roster), std::move(options));
}

}  // namespace tandem::runtime
