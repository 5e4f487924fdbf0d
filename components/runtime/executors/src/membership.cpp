#include "tandem/runtime/membership.hpp"

#include <unistd.h>

#include <algorithm>
#include <optional>
#include <sstream>

#include "tandem/common/digest.hpp"
#include "tandem/runtime/process_probe.hpp"
#include "tandem/transport/topics.hpp"
#include "tandem/transport/wall_clock.hpp"

namespace tandem::runtime {

namespace {
constexpr const char* kProgressTopic = "tandem/progress";
}  // namespace

Membership::Membership(transport::Participant& participant, const QosResolver& qos,
                       const std::vector<RosterMember>& roster, uint64_t run_id, bool wall_stamps,
                       MembershipEvents& events)
    : participant_(participant),
      qos_(qos),
      roster_(roster),
      run_id_(run_id),
      wall_stamps_(wall_stamps),
      events_(events),
      here_{this_host_tag(), static_cast<int32_t>(getpid())} {
  for (const auto& m : roster_) members_[m.component_id].status.member = m;
  for (const auto& [id, m] : members_) member_list_.push_back(&m);
  const auto prof = qos_(kProgressTopic);
  lease_ = lease_of(prof);
  reader_ = participant_.create_reader<msg::Progress>(kProgressTopic, prof);
}

std::chrono::nanoseconds Membership::lease_of(const transport::QosProfile& progress_profile) {
  if (progress_profile.liveliness_lease_ns == transport::kInfiniteNs) return kDefaultLease;
  return std::chrono::nanoseconds(progress_profile.liveliness_lease_ns);
}

LocalProgress& Membership::add_local(const RosterMember& member) {
  LocalProgress& l = locals_.emplace_back();
  l.member = member;
  l.writer = participant_.create_writer<msg::Progress>(kProgressTopic, qos_(kProgressTopic));
  members_.at(member.component_id).local = true;
  return l;
}

void Membership::note_local(const LocalProgress& l) {
  MemberStatus& me = members_.at(l.member.component_id).status;
  me.heard = true;
  me.last_completed_step = l.last_step;
  me.digest = l.digest;
  me.state = l.state;
}

void Membership::publish(LocalProgress& l, const std::string& reason) {
  msg::Progress p;
  p.component_id = l.member.component_id;
  p.header.producer_id = l.member.component_id;
  p.header.step = l.last_step < 0 ? 0 : static_cast<Step>(l.last_step);
  p.header.run_id = run_id_;
  p.header.stamp_ns = wall_stamps_ ? transport::realtime_ns() : std::max<int64_t>(l.last_step, 0) * kStepNs;
  p.last_completed_step = l.last_step;
  p.state = l.state;
  p.digest = l.digest;
  const std::size_t n = std::min(l.unpublished_digests.size(), kMaxStepDigests);
  p.step_digests.assign(l.unpublished_digests.end() - static_cast<std::ptrdiff_t>(n), l.unpublished_digests.end());
  l.unpublished_digests.clear();
  const std::string& why = reason.empty() && l.state == msg::ProgressState::PROGRESS_READY ? l.ready_reason : reason;
  p.reason = why.substr(0, 128);
  p.host_tag = here_.host_tag;
  p.pid = here_.pid;
  l.writer.write(p);
  // Progress is never held back by write batching: the others' windows and leases wait on it.
  participant_.flush_writes();
}

void Membership::publish_all() {
  for (auto& l : locals_) publish(l);
}

void Membership::heartbeat_if_due() {
  const auto now = Clock::now();
  if (now - last_heartbeat_ < lease_ / 4) return;
  last_heartbeat_ = now;
  publish_all();
}

void Membership::poll() {
  reader_.take_each([&](const msg::Progress& p) { take(p); });
}

void Membership::take(const msg::Progress& p) {
  if (p.header.run_id != run_id_) return;  // another run's leftovers
  auto it = members_.find(p.component_id);
  if (it == members_.end()) return;  // not in the roster: ignored (observers, strangers)
  // A local member's progress is known here first-hand; its samples come back over DDS later
  // and would look like a regression.
  if (it->second.local) return;
  MemberRecord& rec = it->second;
  MemberStatus& m = rec.status;
  if (!p.step_digests.empty() && p.step_digests.back() != p.digest) {
    abort("protocol error: " + name(p.component_id) + " progress for step " + std::to_string(p.last_completed_step) +
          " has a last step digest that differs from its digest");
  }
  if (m.heard && p.last_completed_step < m.last_completed_step)
    events_.regressed(p.component_id, m.last_completed_step, p.last_completed_step);
  m.heard = true;
  m.last_completed_step = p.last_completed_step;
  m.state = p.state;
  m.digest = p.digest;
  m.reason = p.reason;
  rec.last_stamp_ns = p.header.stamp_ns;
  rec.last_heard = Clock::now();
  rec.where = {p.host_tag, p.pid};
  const bool was_lost = rec.lost;
  rec.lost = false;
  events_.heard(p.component_id, was_lost);
  if (p.state == msg::ProgressState::PROGRESS_ABORT) {
    // What this process was waiting for goes with it: in a stall, the member that notices
    // first is rarely the one whose frame is missing.
    const std::string here = events_.abort_context();
    abort("aborted by " + name(p.component_id) + ": " + p.reason + (here.empty() ? "" : "; here:" + here));
  }
}

void Membership::check_silence() {
  const auto now = Clock::now();
  for (auto& [id, rec] : members_) {
    if (rec.local || !rec.status.heard || rec.status.state == msg::ProgressState::PROGRESS_DONE || rec.lost) continue;
    const auto silent_for = now - rec.last_heard;
    if (silent_for > lease_) events_.silent(id, silent_for);
  }
}

std::string Membership::lost_text(uint32_t id, std::chrono::nanoseconds silent_for,
                                  const std::string& process_state) const {
  std::ostringstream s;
  s.precision(2);
  s << std::fixed << "member " << name(id) << " lost: no progress for "
    << std::chrono::duration<double>(silent_for).count() << " s (lease "
    << std::chrono::duration<double>(lease_).count() << " s" << process_state << ") at step "
    << members_.at(id).status.last_completed_step;
  return s.str();
}

Membership::Wait Membership::wait_until(const std::function<bool()>& until, Clock::time_point deadline,
                                        bool watch_silence) {
  for (;;) {
    const uint64_t gen = notifier().generation();
    poll();
    heartbeat_if_due();
    if (aborted()) return Wait::Aborted;
    if (until()) return Wait::Met;
    if (watch_silence) check_silence();
    if (Clock::now() > deadline) return Wait::TimedOut;
    notifier().wait_for(gen, std::chrono::milliseconds(20));
  }
}

void Membership::wait_all_done(std::chrono::milliseconds timeout) {
  std::optional<Clock::time_point> done_seen_at;
  const auto all_done = [&] {
    if (!all([](const MemberRecord& r) { return r.status.state == msg::ProgressState::PROGRESS_DONE || r.lost; }))
      return false;
    if (!done_seen_at) done_seen_at = Clock::now();
    return Clock::now() - *done_seen_at > lease_ / 2;
  };
  if (wait_until(all_done, Clock::now() + timeout, true) == Wait::TimedOut) {
    abort("end: members did not finish within " + std::to_string(timeout.count() / 1000) + " s: " +
          names_where([](const MemberRecord& r) { return r.status.state != msg::ProgressState::PROGRESS_DONE; }));
  }
}

std::string Membership::name(uint32_t id) const {
  auto it = members_.find(id);
  if (it == members_.end()) return "component " + std::to_string(id);
  return it->second.status.member.name + " (id " + std::to_string(id) + ")";
}

std::string Membership::names_where(const std::function<bool(const MemberRecord&)>& pred) const {
  std::string s;
  for (const auto& [id, rec] : members_)
    if (pred(rec)) s += (s.empty() ? "" : ", ") + name(id);
  return s;
}

std::vector<MemberStatus> Membership::statuses() const {
  std::vector<MemberStatus> v;
  for (const auto& m : roster_) v.push_back(members_.at(m.component_id).status);
  return v;
}

uint64_t Membership::final_digest() const {
  common::Digest all;
  for (const auto& m : roster_) all.u64(members_.at(m.component_id).status.digest);
  return all.value();
}

bool roster_writes(const std::vector<RosterMember>& roster, const std::string& topic) {
  const transport::TopicInfo* t = transport::default_topic_table().find(topic);
  if (!t || !t->writers) return false;
  for (const auto& m : roster)
    for (const auto& kind : *t->writers)
      if (m.kind == kind) return true;
  return false;
}

}  // namespace tandem::runtime
