// The QosProfile -> Fast DDS mapping, read back from the created entities:
// - a table of profiles, each changing policies away from the defaults; for every row the
//   writer's and reader's get_qos() reads back into the same profile, and the Fast-only fields
//   the mapping derives (announcement period, explicit resource limits, knobs) hold what the
//   mapping promises;
// - profiles Fast DDS cannot honour exactly are TransportErrors naming profile and policy;
// - samples outside their IDL bounds are TransportErrors naming the field, and the writer stays
//   usable;
// - some policies observed in behaviour (deadline, liveliness, incompatible QoS), which also
//   proves the listener counting;
// - bad network configurations and topic/type misuse are clear errors.
#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "backends.hpp"
#include "fastdds_internal.hpp"
#include "fastdds_qos.hpp"
#include "fastdds_test_util.hpp"
#include "tandem/msg/messages.hpp"
#include "tandem/transport/transport.hpp"
#include "tandem/transport/vendor.hpp"
#include "tandem_fastdds_knobs.hpp"
#include "test_domain.hpp"

namespace {

using namespace tandem;
using namespace tandem::transport;
using namespace std::chrono_literals;
namespace dds = eprosima::fastdds::dds;

constexpr int64_t kMs = 1'000'000;

std::unique_ptr<Participant> make(const std::string& name = "fastdds_qos_test") {
  ParticipantOptions o;
  o.vendor = Vendor::FastDds;
  o.domain_id = test::test_domain();
  o.name = name;
  return make_fastdds_participant(o);
}

struct QosRow {
  const char* label;
  std::function<void(QosProfile&)> change;
};

std::vector<QosRow> rows() {
  return {
      {"defaults", [](QosProfile&) {}},
      {"best_effort", [](QosProfile& q) { q.reliability = Reliability::BestEffort; }},
      {"max_blocking_5ms", [](QosProfile& q) { q.max_blocking_time_ns = 5 * kMs; }},
      {"max_blocking_0", [](QosProfile& q) { q.max_blocking_time_ns = 0; }},
      {"max_blocking_infinite", [](QosProfile& q) { q.max_blocking_time_ns = kInfiniteNs; }},
      {"keep_last_7", [](QosProfile& q) { q.history_depth = 7; q.durability_service_depth = 7; }},
      {"keep_all", [](QosProfile& q) { q.history = HistoryKind::KeepAll; }},
      {"transient_local_5",
       [](QosProfile& q) { q.durability = Durability::TransientLocal; q.history_depth = 5; q.durability_service_depth = 5; }},
      {"deadline_30ms", [](QosProfile& q) { q.deadline_ns = 30 * kMs; }},
      {"deadline_odd_ns", [](QosProfile& q) { q.deadline_ns = 1'234'567'891; }},
      {"lifespan_100ms", [](QosProfile& q) { q.lifespan_ns = 100 * kMs; }},
      {"liveliness_automatic_500ms", [](QosProfile& q) { q.liveliness_lease_ns = 500 * kMs; }},
      {"liveliness_manual_150ms",
       [](QosProfile& q) { q.liveliness = LivelinessKind::ManualByTopic; q.liveliness_lease_ns = 150 * kMs; }},
      {"resource_limits_64_8_8",
       [](QosProfile& q) { q.max_samples = 64; q.max_instances = 8; q.max_samples_per_instance = 8; q.history_depth = 8; q.durability_service_depth = 8; }},
      {"resource_limits_instances_only", [](QosProfile& q) { q.max_instances = 16; }},
      {"lockstep_frame_like",
       [](QosProfile& q) {
         q.durability = Durability::TransientLocal;
         q.history_depth = 16;
         q.durability_service_depth = 16;
         q.max_instances = 4;
         q.max_samples_per_instance = 16;
         q.max_samples = 64;
         q.liveliness_lease_ns = 2000 * kMs;
       }},
      {"async_command_like",
       [](QosProfile& q) {
         q.max_blocking_time_ns = 5 * kMs;
         q.deadline_ns = 50 * kMs;
         q.lifespan_ns = 100 * kMs;
         q.liveliness = LivelinessKind::ManualByTopic;
         q.liveliness_lease_ns = 150 * kMs;
       }},
  };
}

int32_t fast_limit(int32_t v) { return v == kUnlimited ? 0 : v; }

void expect_vendor_fields(const QosProfile& p, const dds::DataWriterQos& w, const dds::DataReaderQos& r) {
  using fastdds_gen::kFastKnobs;
  // Resource limits: all three explicitly, unlimited as Fast's 0 (never its 5000/10/400 defaults).
  for (const dds::ResourceLimitsQosPolicy* rl : {&w.resource_limits(), &r.resource_limits()}) {
    EXPECT_EQ(rl->max_samples, fast_limit(p.max_samples));
    EXPECT_EQ(rl->max_instances, fast_limit(p.max_instances));
    EXPECT_EQ(rl->max_samples_per_instance, fast_limit(p.max_samples_per_instance));
  }
  // Liveliness announcement period = lease / 3 (infinite stays infinite).
  for (const dds::LivelinessQosPolicy* l : {&w.liveliness(), &r.liveliness()}) {
    if (p.liveliness_lease_ns == kInfiniteNs) {
      EXPECT_TRUE(l->announcement_period.is_infinite());
    } else {
      EXPECT_EQ(fastdds_detail::from_duration(l->announcement_period), p.liveliness_lease_ns / 3);
    }
  }
  // XCDR1 pinned on both sides.
  ASSERT_EQ(w.representation().m_value.size(), 1u);
  EXPECT_EQ(w.representation().m_value[0], dds::XCDR_DATA_REPRESENTATION);
  ASSERT_EQ(r.type_consistency().representation.m_value.size(), 1u);
  EXPECT_EQ(r.type_consistency().representation.m_value[0], dds::XCDR_DATA_REPRESENTATION);
  // Vendor knobs of qos/vendor/fastdds.json.
  EXPECT_EQ(w.publish_mode().kind, kFastKnobs.publish_mode == fastdds_gen::PublishMode::Synchronous
                                       ? dds::SYNCHRONOUS_PUBLISH_MODE
                                       : dds::ASYNCHRONOUS_PUBLISH_MODE);
  EXPECT_EQ(fastdds_detail::from_duration(w.reliable_writer_qos().times.heartbeatPeriod),
            kFastKnobs.reliable_writer_heartbeat_period_ns);
  EXPECT_EQ(w.reliable_writer_qos().disable_heartbeat_piggyback, !kFastKnobs.reliable_writer_heartbeat_piggyback);
  EXPECT_EQ(w.data_sharing().kind(), dds::OFF);
  EXPECT_EQ(r.data_sharing().kind(), dds::OFF);
}

TEST(FastddsQos, MappingTableReadsBackFromTheEntities) {
  auto p = make();
  for (const QosRow& row : rows()) {
    SCOPED_TRACE(row.label);
    QosProfile q;
    q.name = std::string("table::") + row.label;
    row.change(q);
    auto w = p->create_writer<msg::VehicleState>(std::string("qos/") + row.label, q);
    auto r = p->create_reader<msg::VehicleState>(std::string("qos/") + row.label, q);
    const QosProfile wb = w.qos_readback();
    const QosProfile rb = r.qos_readback();
    EXPECT_TRUE(wb.same_policies(q)) << "writer readback differs";
    EXPECT_TRUE(rb.same_policies(q)) << "reader readback differs";
    EXPECT_EQ(wb.name, q.name);
  }
}

// The vendor objects themselves (get_qos() of the Fast DDS entities), beyond what a profile
// can express. The typed wrappers hide the erased entities, so this uses the erased API.
TEST(FastddsQos, VendorFieldsHoldWhatTheMappingDerives) {
  auto p = make();
  for (const QosRow& row : rows()) {
    SCOPED_TRACE(row.label);
    QosProfile q;
    q.name = std::string("vendor::") + row.label;
    row.change(q);
    const TopicSpec spec{std::string("vendor/") + row.label, msg::VehicleState::kTypeName};
    auto w = p->create_writer_erased(spec, TypeOps::of<msg::VehicleState>(), q);
    auto r = p->create_reader_erased(spec, TypeOps::of<msg::VehicleState>(), q);
    const dds::DataWriterQos wq = fastdds_detail::writer_qos(*w);
    const dds::DataReaderQos rq = fastdds_detail::reader_qos(*r);
    expect_vendor_fields(q, wq, rq);
    EXPECT_EQ(wq.reliability().kind,
              q.reliability == Reliability::Reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS);
    EXPECT_EQ(wq.durability().kind, q.durability == Durability::TransientLocal ? dds::TRANSIENT_LOCAL_DURABILITY_QOS
                                                                             : dds::VOLATILE_DURABILITY_QOS);
    EXPECT_EQ(rq.history().depth, q.history_depth);
    EXPECT_EQ(fastdds_detail::from_duration(rq.deadline().period), q.deadline_ns);
  }
}

TEST(FastddsQos, DurationsConvertExactly) {
  for (int64_t ns : {int64_t{0}, int64_t{1}, int64_t{999'999'999}, int64_t{1'000'000'000}, int64_t{2'147'483'646'999'999'999},
                     kInfiniteNs}) {
    EXPECT_EQ(fastdds_detail::from_duration(fastdds_detail::to_duration(ns, "test")), ns) << ns;
  }
  EXPECT_THROW(fastdds_detail::to_duration(-1, "test"), TransportError);
  EXPECT_THROW(fastdds_detail::to_duration(int64_t{2'147'483'647} * 1'000'000'000, "test"), TransportError);
}

struct BadRow {
  const char* label;
  std::function<void(QosProfile&)> change;
  const char* policy;  // must appear in the error
};

TEST(FastddsQos, ProfilesFastCannotHonourAreErrors) {
  const std::vector<BadRow> bad = {
      {"tl_durability_service_differs",
       [](QosProfile& q) { q.durability = Durability::TransientLocal; q.history_depth = 4; q.durability_service_depth = 8; },
       "durability_service"},
      {"depth_over_max_samples_per_instance",
       [](QosProfile& q) { q.history_depth = 10; q.durability_service_depth = 10; q.max_samples_per_instance = 4; },
       "history.depth"},
      {"depth_over_max_samples", [](QosProfile& q) { q.history_depth = 10; q.durability_service_depth = 10; q.max_samples = 5; },
       "history.depth"},
      {"max_samples_below_product",
       [](QosProfile& q) { q.max_samples = 10; q.max_instances = 4; q.max_samples_per_instance = 5; }, "resource_limits"},
      {"keep_last_zero", [](QosProfile& q) { q.history_depth = 0; }, "history.depth"},
      {"zero_max_instances", [](QosProfile& q) { q.max_instances = 0; }, "resource_limits.max_instances"},
      {"negative_deadline", [](QosProfile& q) { q.deadline_ns = -5; }, "deadline.period"},
      {"zero_lifespan", [](QosProfile& q) { q.lifespan_ns = 0; }, "lifespan.duration"},
      {"huge_lease", [](QosProfile& q) { q.liveliness_lease_ns = int64_t{3'000'000'000} * 1'000'000'000; },
       "liveliness.lease_duration"},
      {"negative_max_blocking", [](QosProfile& q) { q.max_blocking_time_ns = -1; }, "reliability.max_blocking_time"},
  };
  auto p = make();
  for (const BadRow& row : bad) {
    SCOPED_TRACE(row.label);
    QosProfile q;
    q.name = std::string("bad::") + row.label;
    row.change(q);
    for (int side = 0; side < 2; ++side) {
      try {
        if (side == 0) {
          p->create_writer<msg::VehicleState>("bad/topic", q);
        } else {
          p->create_reader<msg::VehicleState>("bad/topic", q);
        }
        ADD_FAILURE() << "accepted on the " << (side == 0 ? "writer" : "reader") << " side";
      } catch (const TransportError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find(q.name), std::string::npos) << m;
        EXPECT_NE(m.find(row.policy), std::string::npos) << m;
        EXPECT_NE(m.find("bad/topic"), std::string::npos) << m;
      }
    }
  }
}

TEST(FastddsQos, SampleOverItsBoundIsAnErrorAndTheWriterStaysUsable) {
  auto pw = make("bound_writer");
  auto pr = make("bound_reader");
  const auto qos = test::reliable_tl(4);
  auto r = pr->create_reader<msg::CableShape>("bound/cable_shape", qos);
  auto w = pw->create_writer<msg::CableShape>("bound/cable_shape", qos);

  msg::CableShape too_long{};
  too_long.p_world_m.resize(513);
  try {
    w.write(too_long);
    ADD_FAILURE() << "a 513-element sequence<Vec3, 512> was accepted";
  } catch (const TransportError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("p_world_m"), std::string::npos) << m;
    EXPECT_NE(m.find("512"), std::string::npos) << m;
    EXPECT_NE(m.find("bound/cable_shape"), std::string::npos) << m;
  }
  msg::CableShape ok{};
  ok.p_world_m.resize(512);
  ok.p_world_m[511].z = 42.0;
  ok.cable_count = 2;
  EXPECT_NO_THROW(w.write(ok));
  std::vector<msg::CableShape> got;
  ASSERT_TRUE(test::wait_until(
      [&] {
        for (auto& s : r.take()) got.push_back(s);
        return !got.empty();
      },
      10s));
  ASSERT_EQ(got.size(), 1u) << "only the valid sample may arrive";
  EXPECT_EQ(got[0], ok);

  auto wp = pw->create_writer<msg::Progress>("bound/progress", qos);
  msg::Progress pr_bad{};
  pr_bad.reason = std::string(129, 'x');
  EXPECT_THROW(wp.write(pr_bad), TransportError);
  pr_bad.reason = "fine";
  pr_bad.state = static_cast<msg::ProgressState>(17);
  EXPECT_THROW(wp.write(pr_bad), TransportError);
}

TEST(FastddsQos, DeadlineMissedIsCountedOnBothSides) {
  auto pw = make("deadline_writer");
  auto pr = make("deadline_reader");
  QosProfile q = test::reliable_tl(1, "behaviour::deadline");
  q.deadline_ns = 50 * kMs;
  auto r = pr->create_reader<msg::VehicleState>("behaviour/deadline", q);
  auto w = pw->create_writer<msg::VehicleState>("behaviour/deadline", q);
  ASSERT_TRUE(test::wait_until([&] { return r.status().matched_writers == 1; }, 10s));
  w.write(msg::VehicleState{});
  // One sample, then silence: both sides must report missed deadlines within a few periods.
  EXPECT_TRUE(test::wait_until([&] { return r.status().deadline_missed_total > 0; }, 5s));
  EXPECT_TRUE(test::wait_until([&] { return w.status().deadline_missed_total > 0; }, 5s));
}

TEST(FastddsQos, ManualLivelinessIsLostWithoutAssertion) {
  auto pw = make("liveliness_writer");
  auto pr = make("liveliness_reader");
  QosProfile q = test::reliable_tl(1, "behaviour::liveliness");
  q.liveliness = LivelinessKind::ManualByTopic;
  q.liveliness_lease_ns = 200 * kMs;
  auto r = pr->create_reader<msg::VelocityCommand>("behaviour/liveliness", q);
  auto w = pw->create_writer<msg::VelocityCommand>("behaviour/liveliness", q);
  ASSERT_TRUE(test::wait_until([&] { return r.status().matched_writers == 1; }, 10s));
  w.write(msg::VelocityCommand{});  // alive
  ASSERT_TRUE(test::wait_until([&] { return r.status().alive_writers == 1; }, 5s));
  // Assert for a while: stays alive.
  const auto until = std::chrono::steady_clock::now() + 600ms;
  while (std::chrono::steady_clock::now() < until) {
    w.assert_liveliness();
    std::this_thread::sleep_for(40ms);
  }
  EXPECT_EQ(r.status().not_alive_writers_total, 0) << "asserted every 40 ms within a 200 ms lease";
  // Then stop: the lease expires on both sides.
  EXPECT_TRUE(test::wait_until([&] { return r.status().not_alive_writers_total >= 1; }, 5s));
  EXPECT_EQ(r.status().alive_writers, 0);
  EXPECT_TRUE(test::wait_until([&] { return w.status().liveliness_lost_total >= 1; }, 5s));
}

TEST(FastddsQos, IncompatibleQosDoesNotMatch) {
  auto pw = make("incompatible_writer");
  auto pr = make("incompatible_reader");
  QosProfile offered = test::reliable_tl(1, "behaviour::best_effort_writer");
  offered.reliability = Reliability::BestEffort;
  offered.durability = Durability::Volatile;
  QosProfile requested = test::reliable_tl(1, "behaviour::reliable_reader");
  auto r = pr->create_reader<msg::HookState>("behaviour/incompatible", requested);
  auto w = pw->create_writer<msg::HookState>("behaviour/incompatible", offered);
  EXPECT_TRUE(test::wait_until([&] { return r.status().incompatible_qos_total > 0; }, 10s));
  EXPECT_TRUE(test::wait_until([&] { return w.status().incompatible_qos_total > 0; }, 10s));
  EXPECT_EQ(r.status().matched_writers, 0);
  EXPECT_EQ(w.status().matched_readers, 0);
}

TEST(FastddsQos, TopicsAreReusedAndTypeClashesRejected) {
  auto p = make();
  QosProfile q;
  q.name = "reuse";
  auto w1 = p->create_writer<msg::LoadForce>("reuse/topic", q);
  auto w2 = p->create_writer<msg::LoadForce>("reuse/topic", q);
  auto r1 = p->create_reader<msg::LoadForce>("reuse/topic", q);
  try {
    p->create_writer<msg::HookState>("reuse/topic", q);
    ADD_FAILURE() << "a second type on the same topic name was accepted";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("tandem::msg::LoadForce"), std::string::npos) << e.what();
  }
  EXPECT_THROW(p->create_writer_erased(TopicSpec{"x", "tandem::msg::Vec3"}, TypeOps::of<msg::Vec3>(), q), TransportError)
      << "Vec3 is not a topic type";
}

TEST(FastddsQos, BadNetworkConfigurationsAreClearErrors) {
  ParticipantOptions o;
  o.vendor = Vendor::FastDds;
  o.domain_id = test::test_domain();
  auto expect_error = [&](const ParticipantOptions& opt, const std::string& needle) {
    try {
      make_fastdds_participant(opt);
      ADD_FAILURE() << "accepted: " << needle;
    } catch (const TransportError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  ParticipantOptions bad = o;
  bad.network.interface_address = "eth0";
  expect_error(bad, "eth0");
  bad = o;
  bad.network.interface_address = "192.0.2.77";  // TEST-NET-1, never a local address
  expect_error(bad, "not an address of this host");
  bad = o;
  bad.network.interface_address = "0.0.0.0";
  expect_error(bad, "0.0.0.0");
  bad = o;
  bad.network.peers = {"localhost"};
  expect_error(bad, "localhost");
  bad = o;
  bad.network.peers.clear();
  bad.network.multicast_on_interface = false;
  expect_error(bad, "neither peers nor multicast");
  bad = o;
  bad.domain_id = 233;
  expect_error(bad, "233");
}

}  // namespace
