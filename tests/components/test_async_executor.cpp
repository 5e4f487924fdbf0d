// The asynchronous executor on the in-process transport: a component acts only on inputs it
// has received (it holds its initial state until then, and the run says how long), and an
// external input takes samples without the run id and without lock-step headers.
#include <gtest/gtest.h>

#include <time.h>

#include <atomic>
#include <thread>

#include "tandem/runtime/async_executor.hpp"
#include "tandem/transport/qos_loader.hpp"
#include "tandem/transport/topics.hpp"
#include "tandem/transport/vendor.hpp"

namespace rt = tandem::runtime;
namespace tr = tandem::transport;
namespace msg = tandem::msg;

namespace {

/// An async run of `steps` steps at `realtime_factor`.
rt::RunOptions async_run(uint64_t run_id, uint64_t steps, double realtime_factor) {
  rt::RunOptions o;
  o.mode = rt::RunMode::Async;
  o.steps = steps;
  o.run_id = run_id;
  o.realtime_factor = realtime_factor;
  return o;
}

rt::QosResolver async_qos() {
  return [](const std::string& topic) {
    return tr::default_topic_table().qos(topic, tr::RunMode::Async, tr::default_qos_profiles());
  };
}

/// Publishes the reference at every step from step `first` on, nothing before.
class LateProducer : public rt::Component {
 public:
  explicit LateProducer(uint64_t first) : first_(first) {}
  void declare_ports(rt::PortSet& p) override { out_ = p.output<msg::Reference>("tandem/reference", rt::Schedule::every_step()); }
  void initialize(rt::StepIO&) override {}
  void step(rt::StepIO& io) override {
    if (io.k() + 1 < first_) return;
    msg::Reference r;
    r.rho = 0.5;
    io.publish(out_, r);
  }
  uint64_t digest() const override { return 0; }

 private:
  uint64_t first_;
  rt::OutputHandle<msg::Reference> out_;
};

/// Needs the reference; also listens to one external obstacle source (key 7), which must not
/// hold it back.
class Needy : public rt::Component {
 public:
  void declare_ports(rt::PortSet& p) override {
    ref_ = p.input<msg::Reference>("tandem/reference", {});
    ext_ = p.input<msg::ObstacleTrackSet>("tandem/obstacle_tracks", {.key = 7u, .external = true});
    // One of tandem's own sources, every sample (so that it does not hold the start back).
    own_ = p.input<msg::ObstacleTrackSet>("tandem/obstacle_tracks", {.key = 8u, .every_sample = true});
  }
  void initialize(rt::StepIO&) override {}
  void step(rt::StepIO& io) override {
    if (first_k < 0) first_k = static_cast<int64_t>(io.k());
    if (!io.get(ref_) && steps_with_reference == 0) ++steps_before_reference;
    if (io.get(ref_)) ++steps_with_reference;
    if (io.get(ext_)) external_seen = true;
    if (!io.get_all(own_).empty()) own_seen = true;
  }
  uint64_t digest() const override { return 0; }
  int64_t first_k = -1;
  int steps_before_reference = 0, steps_with_reference = 0;
  bool external_seen = false, own_seen = false;

 private:
  rt::InputHandle<msg::Reference> ref_;
  rt::InputHandle<msg::ObstacleTrackSet> ext_, own_;
};

}  // namespace

TEST(AsyncExecutor, ComponentHoldsItsInitialStateUntilEveryInputArrived) {
  auto participant = tr::make_participant({tr::Vendor::Local, 78});
  const std::vector<rt::RosterMember> roster = {{1, "producer", "test"}, {2, "needy", "test"}};
  rt::AsyncExecutor exec(*participant, async_qos(), roster, async_run(44, 400, 2.0));  // 200 ms of wall time
  exec.add(roster[0], std::make_unique<LateProducer>(150));
  auto needy = std::make_unique<Needy>();
  Needy* n = needy.get();
  exec.add(roster[1], std::move(needy));
  const rt::RunResult r = exec.run();
  ASSERT_EQ(r.exit_code(), 0) << r.message;
  // Never stepped without its input: the first step is at or after the producer's first frame.
  EXPECT_EQ(n->steps_before_reference, 0);
  EXPECT_GE(n->first_k, 149);
  EXPECT_GT(n->steps_with_reference, 100);
  ASSERT_TRUE(r.startup.held_s.count(2));
  EXPECT_GT(r.startup.held_s.at(2), 0.05);  // 150 steps at RTF 2 = 75 ms of wall time
  ASSERT_TRUE(r.startup.all_running_after_s.has_value());
  EXPECT_GE(*r.startup.all_running_after_s, r.startup.held_s.at(2));
}

TEST(AsyncExecutor, ExternalSourceIsAcceptedWithoutRunIdOrLockstepHeaders) {
  auto participant = tr::make_participant({tr::Vendor::Local, 79});
  const std::vector<rt::RosterMember> roster = {{1, "producer", "test"}, {2, "needy", "test"}};
  rt::AsyncExecutor exec(*participant, async_qos(), roster, async_run(45, 300, 1.0));
  exec.add(roster[0], std::make_unique<LateProducer>(1));
  auto needy = std::make_unique<Needy>();
  Needy* n = needy.get();
  exec.add(roster[1], std::move(needy));
  // An outside application: run id 0, step 0, producer 0, stamp 0, on a declared source (7)
  // and, the same, on a source the component reads as one of tandem's own (8).
  std::atomic<bool> stop{false};
  std::thread outside([&] {
    auto w = participant->create_writer<msg::ObstacleTrackSet>("tandem/obstacle_tracks", async_qos()("tandem/obstacle_tracks"));
    while (!stop) {
      for (uint32_t id : {7u, 8u}) {
        msg::ObstacleTrackSet set;
        set.source_id = id;
        w.write(set);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });
  const rt::RunResult r = exec.run();
  stop = true;
  outside.join();
  ASSERT_EQ(r.exit_code(), 0) << r.message;
  EXPECT_TRUE(n->external_seen);
  EXPECT_FALSE(n->own_seen);  // tandem's own streams still need the run id
}

namespace {

/// Counts its steps.
class Stepper : public rt::Component {
 public:
  void declare_ports(rt::PortSet&) override {}
  void initialize(rt::StepIO&) override {}
  void step(rt::StepIO& io) override {
    if (first_k < 0) first_k = static_cast<int64_t>(io.k());
  }
  uint64_t digest() const override { return 0; }
  std::atomic<int64_t> first_k{-1};
};

/// The Progress another process's member would publish.
msg::Progress peer_progress(uint32_t id, uint64_t run_id, int64_t last_completed_step, msg::ProgressState state) {
  msg::Progress p;
  p.component_id = id;
  p.header.producer_id = id;
  p.header.run_id = run_id;
  p.header.step = last_completed_step < 0 ? 0 : static_cast<uint64_t>(last_completed_step);
  p.last_completed_step = last_completed_step;
  p.state = state;
  return p;
}

}  // namespace

TEST(AsyncExecutor, ALateJoinerStartsAtTheRunsCurrentStepNotAtTheLastProgress) {
  // A restarted member joins a run whose other member said, in a Progress stamped 300 ms ago,
  // that it had completed step 1000 (async Progress goes out every 100 steps). The run is at
  // step 1300 or later now: the joiner must start there, not at 1001, or it would run
  // behind the others for the rest of the run.
  auto pa = tr::make_participant({tr::Vendor::Local, 80}), pb = tr::make_participant({tr::Vendor::Local, 80});
  const std::vector<rt::RosterMember> roster = {{1, "running", "test"}, {2, "restarted", "test"}};
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  msg::Progress p = peer_progress(1, 46, 1000, msg::ProgressState::PROGRESS_RUNNING);
  p.header.stamp_ns = static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec - 300'000'000;
  rt::AsyncExecutor b(*pb, async_qos(), roster, async_run(46, 2000, 1.0));
  auto stepper = std::make_unique<Stepper>();
  Stepper* st = stepper.get();
  b.add(roster[1], std::move(stepper));
  // The running member's Progress, until the joiner steps; then it falls silent and is
  // reported lost after its lease, so the joiner's run ends without it.
  std::atomic<bool> stop{false};
  std::thread running([&] {
    auto w = pa->create_writer<msg::Progress>("tandem/progress", async_qos()("tandem/progress"));
    while (!stop && st->first_k < 0) {
      w.write(p);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  const rt::RunResult r = b.run();
  stop = true;
  running.join();
  ASSERT_EQ(r.exit_code(), 0) << r.message;
  int64_t k_join = -1;
  for (const auto& e : r.membership_changes)
    if (e.rfind("joined a run under way at step ", 0) == 0) k_join = std::stoll(e.substr(31));
  ASSERT_GE(k_join, 1301) << "joined at " << k_join << " (the last Progress said 1000, 300 ms ago)";
  EXPECT_LT(k_join, 1301 + 1000);  // only the joiner's own start-up on top (well under 1 s)
  EXPECT_EQ(st->first_k, k_join);
}

TEST(AsyncExecutor, AMemberStartsOnlyOnceEveryMemberHeardEveryMember) {
  // The peer (member 1, another process) is READY but, for its first 300 ms, has not heard
  // every member yet. This member heard everyone at once: it must say so in its READY, wait for
  // the peer to say the same, and then start at step 0, not "under way". (Before the start
  // waited for that word, a member that heard the last member late joined at the step the
  // others had reached, and their run's first second passed without it.)
  auto pa = tr::make_participant({tr::Vendor::Local, 81}), pb = tr::make_participant({tr::Vendor::Local, 81});
  const std::vector<rt::RosterMember> roster = {{1, "peer", "test"}, {2, "starting", "test"}};
  rt::AsyncExecutor b(*pb, async_qos(), roster, async_run(47, 2000, 1.0));
  auto stepper = std::make_unique<Stepper>();
  Stepper* st = stepper.get();
  b.add(roster[1], std::move(stepper));
  using Steady = std::chrono::steady_clock;
  std::atomic<bool> stop{false};
  bool starting_said_it = false;
  Steady::time_point peer_said_it{}, starting_stepped{};
  std::thread peer([&] {
    auto w = pa->create_writer<msg::Progress>("tandem/progress", async_qos()("tandem/progress"));
    auto r = pa->create_reader<msg::Progress>("tandem/progress", async_qos()("tandem/progress"));
    msg::Progress p = peer_progress(1, 47, -1, msg::ProgressState::PROGRESS_READY);
    const auto t0 = Steady::now();
    while (!stop && st->first_k < 0) {
      if (p.reason.empty() && Steady::now() - t0 > std::chrono::milliseconds(300)) {
        p.reason = "heard every member";
        peer_said_it = Steady::now();
      }
      w.write(p);
      for (const auto& q : r.take())
        starting_said_it = starting_said_it || (q.component_id == 2 && q.state == msg::ProgressState::PROGRESS_READY &&
                                                q.reason == "heard every member");
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    starting_stepped = Steady::now();  // then silent: lost after its lease, the run ends without it
  });
  const rt::RunResult r = b.run();
  stop = true;
  peer.join();
  ASSERT_EQ(r.exit_code(), 0) << r.message;
  EXPECT_TRUE(starting_said_it) << "the starting member's READY never said it heard every member";
  ASSERT_NE(peer_said_it, Steady::time_point{}) << "the member started before the peer said it heard everyone";
  EXPECT_GE(starting_stepped, peer_said_it);
  EXPECT_EQ(st->first_k, 0);
  for (const auto& e : r.membership_changes) EXPECT_EQ(e.rfind("joined a run under way", 0), std::string::npos) << e;
}
