// The asynchronous executor on the in-process transport: a component acts only on inputs it
// has received (it holds its initial state until then, and the run says how long), and an
// external input takes samples without the run id and without lock-step headers.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "tandem/runtime/executor.hpp"
#include "tandem/transport/qos_loader.hpp"
#include "tandem/transport/topics.hpp"

namespace rt = tandem::runtime;
namespace tr = tandem::transport;
namespace msg = tandem::msg;

namespace {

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
  rt::RunOptions o;
  o.mode = rt::RunMode::Async;
  o.steps = 400;
  o.run_id = 44;
  o.realtime_factor = 2.0;  // 200 ms of wall time
  rt::Executor exec(*participant, async_qos(), roster, o);
  exec.add(roster[0], std::make_unique<LateProducer>(150));
  auto needy = std::make_unique<Needy>();
  Needy* n = needy.get();
  exec.add(roster[1], std::move(needy));
  const rt::RunResult r = exec.run();
  ASSERT_EQ(r.exit_code, 0) << r.message;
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
  rt::RunOptions o;
  o.mode = rt::RunMode::Async;
  o.steps = 300;
  o.run_id = 45;
  o.realtime_factor = 1.0;
  rt::Executor exec(*participant, async_qos(), roster, o);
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
  ASSERT_EQ(r.exit_code, 0) << r.message;
  EXPECT_TRUE(n->external_seen);
  EXPECT_FALSE(n->own_seen);  // tandem's own streams still need the run id
}
