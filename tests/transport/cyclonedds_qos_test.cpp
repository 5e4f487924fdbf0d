// QosProfile -> dds_qos_t -> Cyclone entity -> dds_get_qos readback, for every field, including
// the durability_service mirror (dds-runtime.md B.1.4) and what it does for late joiners; the
// errors for values Cyclone cannot honour; and the status counters the listeners keep.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "backends.hpp"
#include "cyclonedds_qos.hpp"
#include "cyclonedds_test_util.hpp"
#include "cyclonedds_types.hpp"
#include "dds/dds.h"
#include "tandem/transport/vendor.hpp"
#include "test_domain.hpp"

namespace tandem {
namespace {

using namespace std::chrono_literals;
using namespace transport;
using cyclonedds::EntityRole;

std::unique_ptr<Participant> participant(const std::string& name = "qos-test") { return cyctest::cyclone_participant(name); }

// Profiles that between them give every QosProfile field a non-default value.
std::vector<QosProfile> mapping_profiles() {
  std::vector<QosProfile> v;
  QosProfile a;
  a.name = "test::ReliableTransientLocal";
  a.reliability = Reliability::Reliable;
  a.max_blocking_time_ns = 250'000'000;
  a.history = HistoryKind::KeepLast;
  a.history_depth = 7;
  a.durability = Durability::TransientLocal;
  a.durability_service_depth = 7;
  a.deadline_ns = 40'000'000;
  a.lifespan_ns = 3'000'000'000;
  a.liveliness = LivelinessKind::Automatic;
  a.liveliness_lease_ns = 2'000'000'000;
  a.max_samples = 700;
  a.max_instances = 100;
  a.max_samples_per_instance = 7;
  v.push_back(a);

  QosProfile b;
  b.name = "test::BestEffortManual";
  b.reliability = Reliability::BestEffort;
  b.max_blocking_time_ns = 0;
  b.history = HistoryKind::KeepLast;
  b.history_depth = 1;
  b.durability = Durability::Volatile;
  b.durability_service_depth = 1;
  b.deadline_ns = 30'000'000;
  b.lifespan_ns = 100'000'000;
  b.liveliness = LivelinessKind::ManualByTopic;
  b.liveliness_lease_ns = 150'000'000;
  v.push_back(b);

  QosProfile c;  // keep-all, infinite everything, unlimited resources
  c.name = "test::KeepAllDefaults";
  c.history = HistoryKind::KeepAll;
  c.history_depth = 1;
  c.durability = Durability::TransientLocal;
  c.durability_service_depth = 32;
  v.push_back(c);
  return v;
}

QosProfile reader_view(QosProfile p) {
  // Writer-only policies: absent from a Cyclone reader (see cyclonedds_qos.hpp).
  p.lifespan_ns = kInfiniteNs;
  p.durability_service_depth = 1;
  return p;
}

std::string describe(const QosProfile& p) {
  return p.name + " rel=" + std::to_string(int(p.reliability)) + " mbt=" + std::to_string(p.max_blocking_time_ns) +
         " hist=" + std::to_string(int(p.history)) + "/" + std::to_string(p.history_depth) +
         " dur=" + std::to_string(int(p.durability)) + " ds=" + std::to_string(p.durability_service_depth) +
         " dl=" + std::to_string(p.deadline_ns) + " ls=" + std::to_string(p.lifespan_ns) +
         " liv=" + std::to_string(int(p.liveliness)) + "/" + std::to_string(p.liveliness_lease_ns) +
         " rl=" + std::to_string(p.max_samples) + "/" + std::to_string(p.max_instances) + "/" +
         std::to_string(p.max_samples_per_instance);
}

TEST(CycloneQos, EveryFieldReadsBackFromTheCreatedEntities) {
  auto pp = participant();
  for (const QosProfile& p : mapping_profiles()) {
    auto w = pp->create_writer<msg::VehicleState>("test/qos_" + p.name.substr(6), p);
    auto r = pp->create_reader<msg::VehicleState>("test/qos_" + p.name.substr(6), p);
    const QosProfile wq = w.qos_readback();
    const QosProfile rq = r.qos_readback();
    EXPECT_TRUE(wq.same_policies(p)) << "writer\n want " << describe(p) << "\n got  " << describe(wq);
    EXPECT_TRUE(rq.same_policies(reader_view(p))) << "reader\n want " << describe(reader_view(p)) << "\n got  "
                                                  << describe(rq);
    EXPECT_EQ(wq.name, p.name);
  }
}

// The raw dds_qos_t: the Cyclone-only musts that QosProfile does not show.
TEST(CycloneQos, MappingPinsXcdr1LatencyBudgetZeroAndMirrorsTheDurabilityService) {
  for (const QosProfile& p : mapping_profiles()) {
    for (EntityRole role : {EntityRole::Writer, EntityRole::Reader}) {
      const auto q = cyclonedds::make_dds_qos(p, role);
      dds_duration_t budget = -1;
      ASSERT_TRUE(dds_qget_latency_budget(q.get(), &budget));
      EXPECT_EQ(budget, 0);
      uint32_t n = 0;
      dds_data_representation_id_t* reps = nullptr;
      ASSERT_TRUE(dds_qget_data_representation(q.get(), &n, &reps));
      ASSERT_EQ(n, 1u);
      EXPECT_EQ(reps[0], DDS_DATA_REPRESENTATION_XCDR1);
      dds_free(reps);
      dds_duration_t cleanup;
      dds_history_kind_t kind;
      int32_t depth, ms, mi, mspi;
      const bool has_ds = dds_qget_durability_service(q.get(), &cleanup, &kind, &depth, &ms, &mi, &mspi);
      if (role == EntityRole::Writer) {
        ASSERT_TRUE(has_ds) << p.name;
        EXPECT_EQ(kind, DDS_HISTORY_KEEP_LAST);
        EXPECT_EQ(depth, p.durability_service_depth);
        EXPECT_EQ(mspi, p.max_samples_per_instance);
      } else {
        EXPECT_FALSE(has_ds) << "durability_service is not a reader policy";
      }
    }
  }
  // And on a created Cyclone writer (dds_get_qos), not just in the dds_qos_t we built.
  auto pp = participant();
  const QosProfile p = mapping_profiles()[0];
  const auto* type = cyclonedds::find_cyclone_type("tandem::msg::Progress");
  const dds_entity_t raw = dds_create_participant(test::test_domain(), nullptr, nullptr);  // shares the domain
  ASSERT_GT(raw, 0);
  const dds_entity_t topic = dds_create_topic(raw, type->descriptor, "test/qos_raw", nullptr, nullptr);
  ASSERT_GT(topic, 0);
  const dds_entity_t wr = dds_create_writer(raw, topic, cyclonedds::make_dds_qos(p, EntityRole::Writer).get(), nullptr);
  ASSERT_GT(wr, 0);
  cyclonedds::QosPtr got(dds_create_qos());
  ASSERT_EQ(dds_get_qos(wr, got.get()), DDS_RETCODE_OK);
  dds_duration_t budget = -1;
  ASSERT_TRUE(dds_qget_latency_budget(got.get(), &budget));
  EXPECT_EQ(budget, 0);
  dds_duration_t cleanup;
  dds_history_kind_t kind;
  int32_t depth, ms, mi, mspi;
  ASSERT_TRUE(dds_qget_durability_service(got.get(), &cleanup, &kind, &depth, &ms, &mi, &mspi));
  EXPECT_EQ(kind, DDS_HISTORY_KEEP_LAST);
  EXPECT_EQ(depth, p.durability_service_depth);
  dds_delete(raw);
}

// Why the mirror matters: Cyclone 0.10 serves late joiners durability_service.history.depth
// samples per instance, not history.depth.
TEST(CycloneQos, LateJoinerReceivesTheDurabilityServiceDepth) {
  auto pp = participant();
  QosProfile p;
  p.name = "test::Tl5";
  p.reliability = Reliability::Reliable;
  p.history = HistoryKind::KeepLast;
  p.history_depth = 5;
  p.durability = Durability::TransientLocal;
  p.durability_service_depth = 5;
  auto w = pp->create_writer<msg::Progress>("test/late_joiner", p);
  for (int i = 0; i < 8; ++i) {
    msg::Progress s{};
    s.component_id = 3;
    s.last_completed_step = i;
    w.write(s);
  }
  auto pp2 = participant("late");
  auto r = pp2->create_reader<msg::Progress>("test/late_joiner", p);
  std::vector<msg::Progress> got;
  cyctest::wait_until(pp2->notifier(), 5s, [&] {
    for (auto& s : r.take()) got.push_back(s);
    return got.size() >= 5;
  });
  // Nothing beyond the depth trickles in later.
  std::this_thread::sleep_for(200ms);
  for (auto& s : r.take()) got.push_back(s);
  ASSERT_EQ(got.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(got[i].last_completed_step, 3 + i);

  // Control: the same writer QoS without the durability_service mirror serves only 1 (the
  // Cyclone default), so the test above would catch a missing mirror.
  const auto* type = cyclonedds::find_cyclone_type("tandem::msg::Progress");
  const dds_entity_t raw = dds_create_participant(test::test_domain(), nullptr, nullptr);
  const dds_entity_t topic = dds_create_topic(raw, type->descriptor, "test/late_joiner_raw", nullptr, nullptr);
  // The reader-role mapping is the writer's minus lifespan and durability_service.
  auto q = cyclonedds::make_dds_qos(p, EntityRole::Reader);
  const dds_entity_t wr = dds_create_writer(raw, topic, q.get(), nullptr);
  ASSERT_GT(wr, 0);
  for (int i = 0; i < 8; ++i) {
    msg::Progress s{};
    s.component_id = 3;
    s.last_completed_step = i;
    transport::cyclonedds::CSample c(*type);
    c.assign(&s);
    ASSERT_EQ(dds_write(wr, c.get()), DDS_RETCODE_OK);
  }
  auto r2 = pp2->create_reader<msg::Progress>("test/late_joiner_raw", p);
  std::vector<msg::Progress> got2;
  cyctest::wait_until(pp2->notifier(), 2s, [&] {
    for (auto& s : r2.take()) got2.push_back(s);
    return !got2.empty();
  });
  std::this_thread::sleep_for(200ms);
  for (auto& s : r2.take()) got2.push_back(s);
  ASSERT_EQ(got2.size(), 1u);
  EXPECT_EQ(got2[0].last_completed_step, 7);
  dds_delete(raw);
}

void expect_rejected(const QosProfile& p, const std::string& policy) {
  try {
    cyclonedds::validate_for_cyclone(p);
    ADD_FAILURE() << "profile accepted, expected an error about " << policy;
  } catch (const TransportError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'" + p.name + "'"), std::string::npos) << m;
    EXPECT_NE(m.find("policy '" + policy + "'"), std::string::npos) << m;
  }
}

TEST(CycloneQos, ValuesCycloneCannotHonourAreErrorsNamingProfileAndPolicy) {
  QosProfile base;
  base.name = "test::Bad";
  EXPECT_NO_THROW(cyclonedds::validate_for_cyclone(base));

  QosProfile p = base;
  p.representation = static_cast<DataRepresentation>(2);  // e.g. XCDR2
  expect_rejected(p, "data_representation");
  p = base;
  p.reliability = static_cast<Reliability>(5);
  expect_rejected(p, "reliability");
  p = base;
  p.durability = static_cast<Durability>(2);  // TRANSIENT: no durability service in Cyclone 0.10
  expect_rejected(p, "durability");
  p = base;
  p.liveliness = static_cast<LivelinessKind>(2);
  expect_rejected(p, "liveliness");
  p = base;
  p.history = static_cast<HistoryKind>(3);
  expect_rejected(p, "history");
  p = base;
  p.history_depth = 0;
  expect_rejected(p, "history");
  p = base;
  p.history_depth = 10;
  p.max_samples_per_instance = 5;
  expect_rejected(p, "history");
  p = base;
  p.max_samples = 4;
  p.max_samples_per_instance = 5;
  expect_rejected(p, "resource_limits");
  p = base;
  p.max_instances = 0;
  expect_rejected(p, "resource_limits");
  p = base;
  p.durability_service_depth = 0;
  expect_rejected(p, "durability_service");
  p = base;
  p.deadline_ns = 0;
  expect_rejected(p, "deadline");
  p = base;
  p.lifespan_ns = -5;
  expect_rejected(p, "lifespan");
  p = base;
  p.liveliness_lease_ns = 0;
  expect_rejected(p, "liveliness");
  p = base;
  p.max_blocking_time_ns = -1;
  expect_rejected(p, "reliability");

  // Through the backend: no entity is created, the error names topic-independent profile/policy.
  auto pp = participant();
  p = base;
  p.representation = static_cast<DataRepresentation>(2);
  EXPECT_THROW(pp->create_writer<msg::Progress>("test/bad_qos", p), TransportError);
  EXPECT_THROW(pp->create_reader<msg::Progress>("test/bad_qos", p), TransportError);
}

TEST(CycloneQos, IncompatibleQosDoesNotMatchAndIsCounted) {
  auto pp = participant();
  QosProfile best_effort;
  best_effort.name = "test::BestEffort";
  best_effort.reliability = Reliability::BestEffort;
  QosProfile reliable;
  reliable.name = "test::Reliable";
  auto w = pp->create_writer<msg::HookState>("test/incompatible", best_effort);
  auto r = pp->create_reader<msg::HookState>("test/incompatible", reliable);
  EXPECT_TRUE(cyctest::wait_until(pp->notifier(), 5s, [&] { return r.status().incompatible_qos_total > 0; }));
  EXPECT_GT(w.status().incompatible_qos_total, 0);
  EXPECT_EQ(r.status().matched_writers, 0);
  EXPECT_EQ(w.status().matched_readers, 0);
  w.write(msg::HookState{});
  std::this_thread::sleep_for(100ms);
  EXPECT_TRUE(r.take().empty());
}

TEST(CycloneQos, DeadlineMissesAndLivelinessChangesAreCounted) {
  auto pp = participant();
  QosProfile p;
  p.name = "test::ManualLease";
  p.reliability = Reliability::Reliable;
  p.deadline_ns = 50'000'000;
  p.liveliness = LivelinessKind::ManualByTopic;
  p.liveliness_lease_ns = 200'000'000;
  auto w = pp->create_writer<msg::VelocityCommand>("test/liveliness", p);
  auto r = pp->create_reader<msg::VelocityCommand>("test/liveliness", p);
  ASSERT_TRUE(cyctest::wait_until(pp->notifier(), 5s, [&] { return r.status().matched_writers == 1; }));
  msg::VelocityCommand c{};
  c.vehicle_id = 2;
  w.write(c);  // asserts liveliness and starts the instance's deadline
  ASSERT_TRUE(cyctest::wait_until(pp->notifier(), 5s, [&] { return r.status().alive_writers == 1; }));
  // assert_liveliness every 50 ms keeps the 200 ms lease alive for 3 leases.
  for (int i = 0; i < 12; ++i) {
    w.assert_liveliness();
    std::this_thread::sleep_for(50ms);
  }
  EXPECT_EQ(r.status().alive_writers, 1);
  EXPECT_EQ(r.status().not_alive_writers_total, 0) << "assert_liveliness did not renew the lease";
  EXPECT_EQ(w.status().liveliness_lost_total, 0);
  // Silence for more than the lease and the deadline: not alive, deadlines missed.
  ASSERT_TRUE(cyctest::wait_until(pp->notifier(), 5s, [&] { return r.status().not_alive_writers_total >= 1; }));
  EXPECT_EQ(r.status().alive_writers, 0);
  EXPECT_GE(w.status().liveliness_lost_total, 1);
  ASSERT_TRUE(cyctest::wait_until(pp->notifier(), 5s, [&] { return r.status().deadline_missed_total >= 1; }));
  EXPECT_GE(w.status().deadline_missed_total, 1);
  // Cyclone 0.10 revives a writer that has lost its liveliness on its next write (an assert
  // alone renews only a lease that has not yet expired, here as across processes).
  w.write(c);
  EXPECT_TRUE(cyctest::wait_until(pp->notifier(), 5s, [&] { return r.status().alive_writers == 1; }));
}

}  // namespace
}  // namespace tandem
