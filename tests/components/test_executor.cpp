// The lock-step executor on the in-process transport, with small test components: the wait
// rule hands exactly the scheduled frames, protocol errors abort naming the culprit, and a
// missing member is named at start.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <map>
#include <optional>
#include <thread>

#include "tandem/common/digest.hpp"
#include "tandem/runtime/lockstep_executor.hpp"
#include "sleeping_child.hpp"
#include "tandem/runtime/process_probe.hpp"
#include "tandem/transport/qos_loader.hpp"
#include "tandem/transport/topics.hpp"
#include "tandem/transport/vendor.hpp"

namespace rt = tandem::runtime;
namespace tr = tandem::transport;
namespace msg = tandem::msg;

namespace {

rt::QosResolver lockstep_qos() {
  return [](const std::string& topic) {
    return tr::default_topic_table().qos(topic, tr::RunMode::Lockstep, tr::default_qos_profiles());
  };
}

/// Publishes a 60 Hz "reference" whose rho carries the step it is published for; with
/// `duplicate`, the first tick after step 100 goes out twice (a protocol error).
class Producer : public rt::Component {
 public:
  explicit Producer(bool duplicate = false) : duplicate_(duplicate) {}
  void declare_ports(rt::PortSet& p) override { out_ = p.output<msg::Reference>("tandem/reference", rt::Schedule::at_rate(60)); }
  void initialize(rt::StepIO& io) override { send(io, 0); }
  void step(rt::StepIO& io) override {
    if (!rt::Schedule::at_rate(60).contains(io.k() + 1)) return;
    send(io, io.k() + 1);
    if (duplicate_ && !duplicated_ && io.k() + 1 > 100) {
      send(io, io.k() + 1);
      duplicated_ = true;
    }
  }
  uint64_t digest() const override { return sent_; }

 private:
  void send(rt::StepIO& io, uint64_t step) {
    msg::Reference r;
    r.rho = static_cast<double>(step);
    io.publish(out_, r);
    ++sent_;
  }
  bool duplicate_;
  bool duplicated_ = false;
  rt::OutputHandle<msg::Reference> out_;
  uint64_t sent_ = 0;
};

/// Needs the reference at every step with latency L; records which frame it was handed.
class Consumer : public rt::Component {
 public:
  explicit Consumer(int64_t latency) : latency_(latency) {}
  void declare_ports(rt::PortSet& p) override {
    in_ = p.input<msg::Reference>("tandem/reference", {.frames = rt::Schedule::at_rate(60), .latency_steps = latency_});
  }
  void initialize(rt::StepIO&) override {}
  void step(rt::StepIO& io) override {
    const msg::Reference* r = io.get(in_);
    seen.push_back(r ? static_cast<int64_t>(r->header.step) : -1);
    if (r) {
      EXPECT_EQ(r->rho, static_cast<double>(r->header.step));
    }
    d_.u64(seen.back());
  }
  uint64_t digest() const override { return d_.value(); }
  std::vector<int64_t> seen;

 private:
  int64_t latency_;
  rt::InputHandle<msg::Reference> in_;
  tandem::common::Digest d_;
};

struct Rig {
  std::unique_ptr<tr::Participant> participant = tr::make_participant({tr::Vendor::Local, 77});
  std::vector<rt::RosterMember> roster = {{1, "producer", "test"}, {2, "consumer", "test"}};
};

}  // namespace

TEST(LockstepExecutor, HandsExactlyTheScheduledFrame) {
  // -1: the frame the producer publishes in the same iteration (Gauss-Seidel order).
  for (int64_t latency : {-1, 0, 1, 17}) {
    Rig run;
    rt::RunOptions o;
    o.steps = 500;
    o.run_id = 42;
    rt::LockstepExecutor exec(*run.participant, lockstep_qos(), run.roster, o);
    exec.add(run.roster[0], std::make_unique<Producer>());
    auto consumer = std::make_unique<Consumer>(latency);
    Consumer* c = consumer.get();
    exec.add(run.roster[1], std::move(consumer));
    const rt::RunResult r = exec.run();
    ASSERT_EQ(r.exit_code(), 0) << r.message;
    ASSERT_EQ(c->seen.size(), 500u);
    for (int64_t k = 0; k < 500; ++k) {
      const auto want = rt::Schedule::at_rate(60).latest_at_or_before(k - latency);
      EXPECT_EQ(c->seen[k], want ? static_cast<int64_t>(*want) : -1) << "k " << k << " latency " << latency;
    }
  }
}

TEST(LockstepExecutor, DuplicateFrameAbortsNamingTheProducer) {
  Rig run;
  rt::RunOptions o;
  o.steps = 300;
  o.run_id = 43;
  rt::LockstepExecutor exec(*run.participant, lockstep_qos(), run.roster, o);
  exec.add(run.roster[0], std::make_unique<Producer>(true));
  exec.add(run.roster[1], std::make_unique<Consumer>(0));
  const rt::RunResult r = exec.run();
  EXPECT_EQ(r.exit_code(), 2);
  EXPECT_NE(r.message.find("duplicate frame tandem/reference step"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("from producer (id 1)"), std::string::npos) << r.message;
}

TEST(LockstepExecutor, MissingMemberIsNamedAtStart) {
  Rig run;
  run.roster.push_back({3, "ghost", "test"});
  rt::RunOptions o;
  o.steps = 10;
  o.run_id = 44;
  o.start_timeout = std::chrono::milliseconds(500);
  rt::LockstepExecutor exec(*run.participant, lockstep_qos(), run.roster, o);
  exec.add(run.roster[0], std::make_unique<Producer>());
  exec.add(run.roster[1], std::make_unique<Consumer>(0));
  const rt::RunResult r = exec.run();
  EXPECT_EQ(r.exit_code(), 2);
  EXPECT_NE(r.message.find("never became ready"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("ghost (id 3)"), std::string::npos) << r.message;
}

/// What the executor told a ReportingProducer at the end of the run. Owned by the test: the
/// executor owns (and destroys) the component itself.
struct Heard {
  int calls = 0;
  rt::RunStatus status = rt::RunStatus::Done;
  bool whole_run_here = false;
  uint64_t written = 0;
};

/// A Producer that reports, at the end of the run, what the executor told it.
class ReportingProducer : public Producer {
 public:
  ReportingProducer(bool duplicate, bool fail, Heard& heard) : Producer(duplicate), fail_(fail), heard_(heard) {}
  rt::EndReport end_run(const rt::RunEnd& end) override {
    ++heard_.calls;
    heard_.status = end.result.status;
    heard_.whole_run_here = end.whole_run_here;
    const auto it = end.result.written.find({"tandem/reference", 0});
    heard_.written = it == end.result.written.end() ? 0 : it->second;
    rt::EndReport report;
    report.log.push_back("producer wrote " + std::to_string(heard_.written));
    if (fail_) report.failure = "the producer's own check failed";
    return report;
  }

 private:
  bool fail_;
  Heard& heard_;
};

/// A 300-step run of `producer` and, with `with_consumer`, a consumer in the same process
/// (without it the consumer never comes and the start times out after 300 ms).
rt::RunResult run_reporting(std::unique_ptr<ReportingProducer> producer, uint64_t run_id, bool with_consumer = true) {
  Rig run;
  rt::RunOptions o;
  o.steps = 300;
  o.run_id = run_id;
  o.start_timeout = std::chrono::milliseconds(300);
  rt::LockstepExecutor exec(*run.participant, lockstep_qos(), run.roster, o);
  exec.add(run.roster[0], std::move(producer));
  if (with_consumer) exec.add(run.roster[1], std::make_unique<Consumer>(0));
  return exec.run();
}

TEST(LockstepExecutor, EveryComponentHearsTheEndOfTheRunOnceWithWhatItsProcessWrote) {
  Heard heard;
  Heard* p = &heard;
  auto producer = std::make_unique<ReportingProducer>(false, true, heard);
  const rt::RunResult r = run_reporting(std::move(producer), 48);
  ASSERT_EQ(r.status, rt::RunStatus::Done) << r.message;
  EXPECT_EQ(p->calls, 1);
  EXPECT_EQ(p->status, rt::RunStatus::Done);
  EXPECT_TRUE(p->whole_run_here);
  // The step-0 frame and one per 60 Hz step up to step 300 (published in iteration 299).
  uint64_t frames = 0;
  while (rt::Schedule::at_rate(60).step_of(frames) <= 300) ++frames;
  EXPECT_EQ(p->written, frames);
  EXPECT_EQ(r.written.at({"tandem/reference", 0}), frames);
  ASSERT_EQ(r.end_reports.size(), 2u);  // in the order added; the consumer says nothing
  EXPECT_EQ(r.end_reports[0].component, "producer");
  EXPECT_EQ(r.end_reports[0].report.log, std::vector<std::string>{"producer wrote " + std::to_string(frames)});
  EXPECT_TRUE(r.end_reports[1].report.log.empty());
  EXPECT_EQ(r.end_reports[0].report.failure, "the producer's own check failed");
  EXPECT_FALSE(r.end_reports[1].report.failure.has_value());
}

TEST(LockstepExecutor, AnAbortedRunStillCallsTheEndOfRunHookWithItsStatus) {
  Heard heard;
  Heard* p = &heard;
  auto producer = std::make_unique<ReportingProducer>(true, false, heard);  // a duplicate frame aborts
  const rt::RunResult r = run_reporting(std::move(producer), 49);
  ASSERT_EQ(r.status, rt::RunStatus::Aborted);
  EXPECT_EQ(p->calls, 1);
  EXPECT_EQ(p->status, rt::RunStatus::Aborted);
  for (const auto& e : r.end_reports) EXPECT_FALSE(e.report.failure.has_value()) << e.component;
}

TEST(LockstepExecutor, AMemberInAnotherProcessMeansTheRunIsNotWholeHere) {
  Heard heard;
  Heard* p = &heard;
  auto producer = std::make_unique<ReportingProducer>(false, false, heard);
  const rt::RunResult r = run_reporting(std::move(producer), 50, false);
  EXPECT_EQ(r.status, rt::RunStatus::Aborted);
  EXPECT_EQ(p->calls, 1);
  EXPECT_FALSE(p->whole_run_here);
}

TEST(LockstepExecutor, SameInputsSameDigests) {
  std::vector<uint64_t> finals;
  for (int i = 0; i < 2; ++i) {
    Rig run;
    rt::RunOptions o;
    o.steps = 400;
    o.run_id = 45 + i;
    rt::LockstepExecutor exec(*run.participant, lockstep_qos(), run.roster, o);
    exec.add(run.roster[0], std::make_unique<Producer>());
    exec.add(run.roster[1], std::make_unique<Consumer>(3));
    const auto r = exec.run();
    ASSERT_EQ(r.exit_code(), 0) << r.message;
    finals.push_back(r.final_digest);
  }
  EXPECT_EQ(finals[0], finals[1]);
}

namespace {
/// Publishes a VelocityCommand with its key every step and needs the other's with latency L.
class Echo : public rt::Component {
 public:
  Echo(uint32_t me, uint32_t other, int64_t latency) : me_(me), other_(other), latency_(latency) {}
  void declare_ports(rt::PortSet& p) override {
    out_ = p.output<msg::VelocityCommand>("tandem/velocity_command", rt::Schedule::every_step());
    in_ = p.input<msg::VelocityCommand>("tandem/velocity_command", {.key = other_, .latency_steps = latency_});
  }
  void initialize(rt::StepIO& io) override { send(io); }
  void step(rt::StepIO& io) override {
    if (const auto* c = io.get(in_)) seen.push_back(static_cast<int64_t>(c->header.step));
    send(io);
  }
  uint64_t digest() const override { return seen.size(); }
  std::vector<int64_t> seen;

 private:
  void send(rt::StepIO& io) {
    msg::VelocityCommand c;
    c.vehicle_id = me_;
    io.publish(out_, c);
  }
  uint32_t me_, other_;
  int64_t latency_;
  rt::OutputHandle<msg::VelocityCommand> out_;
  rt::InputHandle<msg::VelocityCommand> in_;
};
}  // namespace

TEST(LockstepExecutor, GaussSeidelOrderOneWayRuns) {
  // 1 reads 2's frame of the previous iteration (latency 0), 2 reads 1's frame of this
  // iteration (latency -1): 2 always waits for 1, and each sees exactly the named frame.
  Rig run;
  rt::RunOptions o;
  o.steps = 200;
  o.run_id = 50;
  rt::LockstepExecutor exec(*run.participant, lockstep_qos(), run.roster, o);
  auto a = std::make_unique<Echo>(1, 2, 0), b = std::make_unique<Echo>(2, 1, -1);
  Echo *pa = a.get(), *pb = b.get();
  exec.add(run.roster[0], std::move(a));
  exec.add(run.roster[1], std::move(b));
  const rt::RunResult r = exec.run();
  ASSERT_EQ(r.exit_code(), 0) << r.message;
  ASSERT_EQ(pa->seen.size(), 200u);
  ASSERT_EQ(pb->seen.size(), 200u);
  for (int64_t k = 0; k < 200; ++k) {
    EXPECT_EQ(pa->seen[k], k);
    EXPECT_EQ(pb->seen[k], k + 1);
  }
}

TEST(LockstepExecutor, SameIterationCycleAbortsAsAStallNamingTheWaits) {
  // Both read the other's frame of the same iteration: nobody can start step 0.
  Rig run;
  rt::RunOptions o;
  o.steps = 50;
  o.run_id = 51;
  o.stall_timeout = std::chrono::milliseconds(300);
  rt::LockstepExecutor exec(*run.participant, lockstep_qos(), run.roster, o);
  exec.add(run.roster[0], std::make_unique<Echo>(1, 2, -1));
  exec.add(run.roster[1], std::make_unique<Echo>(2, 1, -1));
  const rt::RunResult r = exec.run();
  EXPECT_EQ(r.exit_code(), 2);
  EXPECT_NE(r.message.find("stalled"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("producer at step 0 waits for tandem/velocity_command key 2 step 1"), std::string::npos)
      << r.message;
}

namespace {
/// A reader of tandem/progress deep enough to keep every sample of a short run.
tr::Reader<msg::Progress> progress_recorder(tr::Participant& p) {
  tr::QosProfile q = lockstep_qos()("tandem/progress");
  q.history_depth = 4096;
  q.max_samples_per_instance = 4096;
  q.max_samples = 4096 * q.max_instances;
  return p.create_reader<msg::Progress>("tandem/progress", q);
}

struct DigestLog {
  std::map<uint32_t, std::vector<uint64_t>> per_component;
  std::function<void(uint32_t, rt::Step, uint64_t)> sink() {
    return [this](uint32_t id, rt::Step k, uint64_t d) {
      EXPECT_EQ(per_component[id].size(), k) << "component " << id;
      per_component[id].push_back(d);
    };
  }
};
}  // namespace

TEST(LockstepExecutor, ProgressCarriesEveryStepDigestInBatches) {
  for (uint32_t every : {1u, 8u, 64u}) {
    Rig run;
    auto observer = tr::make_participant({tr::Vendor::Local, 77});
    auto recorder = progress_recorder(*observer);
    DigestLog log;
    rt::RunOptions o;
    o.steps = 500;
    o.run_id = 60 + every;
    o.progress_every_steps = every;
    o.on_digest = log.sink();
    rt::LockstepExecutor exec(*run.participant, lockstep_qos(), run.roster, o);
    exec.add(run.roster[0], std::make_unique<Producer>());
    exec.add(run.roster[1], std::make_unique<Consumer>(3));
    const rt::RunResult r = exec.run();
    ASSERT_EQ(r.exit_code(), 0) << r.message;
    std::map<uint32_t, std::vector<uint64_t>> on_wire;
    std::map<uint32_t, std::size_t> running_samples;
    std::map<uint32_t, int64_t> last_step;
    for (const msg::Progress& p : recorder.take()) {
      if (!p.step_digests.empty()) {
        EXPECT_EQ(p.step_digests.back(), p.digest);
        EXPECT_LE(p.step_digests.size(), every);
      }
      auto& steps = on_wire[p.component_id];
      steps.insert(steps.end(), p.step_digests.begin(), p.step_digests.end());
      // The digests of a sample end at its last completed step.
      EXPECT_EQ(static_cast<int64_t>(steps.size()) - 1, p.last_completed_step) << "component " << p.component_id;
      if (p.state == msg::ProgressState::PROGRESS_RUNNING) ++running_samples[p.component_id];
      last_step[p.component_id] = p.last_completed_step;
    }
    for (uint32_t id : {1u, 2u}) {
      EXPECT_EQ(on_wire[id], log.per_component[id]) << "every " << every << " component " << id;
      EXPECT_EQ(last_step[id], 499);
      // One sample per `every` steps (the last batch goes out as DONE): nothing waits in one
      // process, so no sample goes out early.
      EXPECT_EQ(running_samples[id], (500 - 1) / every) << "every " << every << " component " << id;
    }
  }
}

TEST(LockstepExecutor, ProgressBatchingChangesNoDigestAndNeverDeadlocksTheWindow) {
  // Producer and consumer in two executors (two "processes" on the in-process bus), so the
  // window works from Progress samples alone; P > W forces the idle publication to keep
  // the run going.
  std::optional<std::vector<uint64_t>> reference;
  for (auto [window, every] : {std::pair{16u, 1u}, std::pair{4u, 8u}, std::pair{16u, 64u}}) {
    auto pa = tr::make_participant({tr::Vendor::Local, 79}), pb = tr::make_participant({tr::Vendor::Local, 79});
    auto observer = tr::make_participant({tr::Vendor::Local, 79});
    auto recorder = progress_recorder(*observer);
    const std::vector<rt::RosterMember> roster = {{1, "producer", "a"}, {2, "consumer", "b"}};
    DigestLog log_a, log_b;
    rt::RunOptions o;
    o.steps = 600;
    o.run_id = 70 + window * 100 + every;
    o.window_steps = window;
    o.progress_every_steps = every;
    o.stall_timeout = std::chrono::milliseconds(5000);
    rt::RunOptions oa = o, ob = o;
    oa.on_digest = log_a.sink();
    ob.on_digest = log_b.sink();
    rt::LockstepExecutor a(*pa, lockstep_qos(), roster, oa), b(*pb, lockstep_qos(), roster, ob);
    a.add(roster[0], std::make_unique<Producer>());
    b.add(roster[1], std::make_unique<Consumer>(1));
    rt::RunResult ra;
    std::thread ta([&] { ra = a.run(); });
    const rt::RunResult rb = b.run();
    ta.join();
    ASSERT_EQ(ra.exit_code(), 0) << ra.message;
    ASSERT_EQ(rb.exit_code(), 0) << rb.message;
    EXPECT_EQ(ra.final_digest, rb.final_digest);
    std::vector<uint64_t> both = log_a.per_component[1];
    both.insert(both.end(), log_b.per_component[2].begin(), log_b.per_component[2].end());
    ASSERT_EQ(both.size(), 1200u);
    if (!reference) reference = both;
    // Samples that go out early (after a wait) say RUNNING once a step is done.
    for (const msg::Progress& p : recorder.take()) {
      if (p.state == msg::ProgressState::PROGRESS_READY) {
        EXPECT_EQ(p.last_completed_step, -1) << "component " << p.component_id;
      }
    }
    EXPECT_EQ(both, *reference) << "window " << window << " every " << every;
  }
}

TEST(LockstepExecutor, ProgressEveryStepsOutsideItsBoundIsRejected) {
  Rig run;
  for (uint32_t every : {0u, 65u}) {
    rt::RunOptions o;
    o.steps = 10;
    o.progress_every_steps = every;
    EXPECT_THROW(rt::LockstepExecutor(*run.participant, lockstep_qos(), run.roster, o), rt::RunError) << every;
  }
}

TEST(LockstepExecutor, ProgressWhoseDigestsDisagreeAbortsNamingTheSender) {
  // A member's Progress arrives over the network: its last step digest must be its digest.
  Rig run;
  run.roster.push_back({3, "liar", "elsewhere"});
  rt::RunOptions o;
  o.steps = 200;
  o.run_id = 80;
  o.start_timeout = std::chrono::milliseconds(3000);
  rt::LockstepExecutor exec(*run.participant, lockstep_qos(), run.roster, o);
  exec.add(run.roster[0], std::make_unique<Producer>());
  exec.add(run.roster[1], std::make_unique<Consumer>(0));
  auto remote = tr::make_participant({tr::Vendor::Local, 77});
  auto w = remote->create_writer<msg::Progress>("tandem/progress", lockstep_qos()("tandem/progress"));
  std::atomic<bool> stop{false};
  std::thread liar([&] {
    msg::Progress p;
    p.component_id = 3;
    p.header.producer_id = 3;
    p.header.run_id = 80;
    p.last_completed_step = -1;
    p.state = msg::ProgressState::PROGRESS_READY;
    w.write(p);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    p.last_completed_step = 1;
    p.state = msg::ProgressState::PROGRESS_RUNNING;
    p.digest = 7;
    p.step_digests = {5, 6};
    while (!stop) {
      w.write(p);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  const rt::RunResult r = exec.run();
  stop = true;
  liar.join();
  EXPECT_EQ(r.exit_code(), 2);
  EXPECT_NE(r.message.find("protocol error: liar (id 3) progress for step 1"), std::string::npos) << r.message;
}

namespace {

// A remote roster member (id 3, "slow") on its own participant: READY for 1 s, then nothing
// until `silent` has passed, then DONE at the last step. Its Progress says it runs as process
// `pid` on the host `host_tag`.
rt::RunResult run_beside_a_silent_member(std::chrono::milliseconds silent, uint64_t host_tag, int32_t pid) {
  Rig run;
  run.roster.push_back({3, "slow", "elsewhere"});
  rt::RunOptions o;
  o.steps = 100;
  o.run_id = 81;
  o.stall_timeout = std::chrono::milliseconds(6000);
  rt::LockstepExecutor exec(*run.participant, lockstep_qos(), run.roster, o);
  exec.add(run.roster[0], std::make_unique<Producer>());
  exec.add(run.roster[1], std::make_unique<Consumer>(0));
  auto remote = tr::make_participant({tr::Vendor::Local, 77});
  auto w = remote->create_writer<msg::Progress>("tandem/progress", lockstep_qos()("tandem/progress"));
  std::thread slow([&] {
    msg::Progress p;
    p.component_id = 3;
    p.header.producer_id = 3;
    p.header.run_id = 81;
    p.last_completed_step = -1;
    p.state = msg::ProgressState::PROGRESS_READY;
    p.host_tag = host_tag;
    p.pid = pid;
    for (int i = 0; i < 10; ++i) {
      w.write(p);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    std::this_thread::sleep_for(silent);
    p.last_completed_step = 99;
    p.state = msg::ProgressState::PROGRESS_DONE;
    p.digest = 9;
    p.step_digests = {9};
    w.write(p);
  });
  rt::RunResult r = exec.run();
  slow.join();
  return r;
}

bool has_event(const rt::RunResult& r, const std::string& what) {
  return std::any_of(r.late_members.begin(), r.late_members.end(), [&](const std::string& e) { return e.find(what) != std::string::npos; });
}

}  // namespace

TEST(Membership, LeaseIsTheProgressProfilesOrTwoSecondsWithoutOne) {
  // Lock-step's Progress has no DDS lease (qos/profiles.xml); the run's own is 2 s. The async
  // profile's 1 s MANUAL_BY_TOPIC lease is the run's there. The launcher times its supervision
  // with the same function.
  const auto& table = tandem::transport::default_topic_table();
  const auto& profiles = tandem::transport::default_qos_profiles();
  const auto lockstep = table.qos("tandem/progress", tandem::transport::RunMode::Lockstep, profiles);
  EXPECT_EQ(lockstep.liveliness_lease_ns, tandem::transport::kInfiniteNs);
  EXPECT_EQ(rt::Membership::lease_of(lockstep), std::chrono::seconds(2));
  const auto async = table.qos("tandem/progress", tandem::transport::RunMode::Async, profiles);
  EXPECT_EQ(rt::Membership::lease_of(async), std::chrono::seconds(1));
}

TEST(LockstepExecutor, MemberSilentLongerThanTheLeaseWhoseProcessRunsOnlySlowsTheRun) {
  // A starved member's Progress can come seconds late. Its process exists, so the run waits
  // for it (bounded by the stall timeout) instead of declaring it lost after the 2 s lease.
  const pid_t child = tandem::test::sleeping_child();
  ASSERT_GT(child, 0);
  const auto t0 = std::chrono::steady_clock::now();
  const rt::RunResult r = run_beside_a_silent_member(std::chrono::milliseconds(3000), rt::this_host_tag(), child);
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  EXPECT_EQ(r.exit_code(), 0) << r.message;
  EXPECT_GE(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(4000));
  EXPECT_TRUE(has_event(r, "member slow (id 3) silent for the lease but its process " + std::to_string(child) + " runs"));
}

TEST(LockstepExecutor, SilentMemberWhoseProcessEndedIsLostAfterTheLease) {
  const pid_t child = tandem::test::sleeping_child();
  ASSERT_GT(child, 0);
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  const rt::RunResult r = run_beside_a_silent_member(std::chrono::milliseconds(5000), rt::this_host_tag(), child);
  EXPECT_EQ(r.exit_code(), 2);
  EXPECT_NE(r.message.find("member slow (id 3) lost: no progress for"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("its process " + std::to_string(child) + " gone"), std::string::npos) << r.message;
  EXPECT_LT(r.wall_s, 5.5) << "not detected before the stall timeout (6 s)";
}

TEST(LockstepExecutor, SilentMemberWhoseProcessIsStoppedIsLostAfterTheLease) {
  // A stopped process makes no progress until someone continues it: a hang, not starvation.
  const pid_t child = tandem::test::sleeping_child();
  ASSERT_GT(child, 0);
  kill(child, SIGSTOP);
  const rt::RunResult r = run_beside_a_silent_member(std::chrono::milliseconds(5000), rt::this_host_tag(), child);
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  EXPECT_EQ(r.exit_code(), 2);
  EXPECT_NE(r.message.find("its process " + std::to_string(child) + " stopped"), std::string::npos) << r.message;
  EXPECT_LT(r.wall_s, 5.5);
}

TEST(LockstepExecutor, SilentMemberOnAnotherHostIsLostAfterTheLeaseEvenIfAPidMatches) {
  // Its pid means nothing here: the plain lease decides (a live process of ours has that pid).
  const rt::RunResult r = run_beside_a_silent_member(std::chrono::milliseconds(5000), rt::this_host_tag() ^ 1, getpid());
  EXPECT_EQ(r.exit_code(), 2);
  EXPECT_NE(r.message.find("member slow (id 3) lost: no progress for"), std::string::npos) << r.message;
  EXPECT_EQ(r.message.find("its process"), std::string::npos) << r.message;
  EXPECT_LT(r.wall_s, 5.5);
}

TEST(PortSet, LatencyBelowMinusOneIsRejected) {
  auto participant = tr::make_participant({tr::Vendor::Local, 78});
  rt::PortSet ports(*participant, lockstep_qos(), tr::RunMode::Lockstep);
  EXPECT_THROW(ports.input<msg::Reference>("tandem/reference", {.latency_steps = -2}), std::logic_error);
}
