// Behaviour specific to the local (in-process) backend that the shared conformance suite does
// not reach: resource-limit handling, type clashes, domains, and take() reentrancy.
#include <gtest/gtest.h>

#include <random>

#include "tandem/msg/messages.hpp"
#include "tandem/transport/random_sample.hpp"
#include "tandem/transport/vendor.hpp"
#include "transport_test_util.hpp"

namespace tandem::test {
namespace {

using namespace std::chrono_literals;
using transport::Durability;
using transport::Vendor;

std::unique_ptr<transport::Participant> local(uint32_t domain = 3) {
  return transport::make_participant(transport::ParticipantOptions{Vendor::Local, domain, "local_test", {}});
}

msg::VehicleState sample(uint32_t id, uint64_t step) {
  msg::VehicleState s;
  s.vehicle_id = id;
  s.header.step = step;
  return s;
}

TEST(LocalBackend, ReliableKeepAllWriterTimesOutWhenTheReaderIsFullThenRecovers) {
  auto p = local();
  auto q = reliable_qos(1, Durability::Volatile, "test::KeepAll3");
  q.history = transport::HistoryKind::KeepAll;
  q.max_samples = 3;
  q.max_samples_per_instance = 3;
  q.max_blocking_time_ns = 50'000'000;
  auto r = p->create_reader<msg::VehicleState>(unique_topic("t"), q);
  auto wq = q;
  wq.max_samples = transport::kUnlimited;
  wq.max_samples_per_instance = transport::kUnlimited;
  auto w = p->create_writer<msg::VehicleState>(unique_topic("t"), wq);
  for (uint64_t i = 0; i < 3; ++i) w.write(sample(1, i));
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_THROW(w.write(sample(1, 3)), transport::TransportError);
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 45ms) << "the writer must block for max_blocking_time";
  EXPECT_EQ(r.take().size(), 3u);
  EXPECT_NO_THROW(w.write(sample(1, 4)));
  auto got = r.take();
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].header.step, 4u);
}

TEST(LocalBackend, BestEffortReaderRejectsWhatDoesNotFit) {
  auto p = local();
  auto q = reliable_qos(1, Durability::Volatile, "test::Limits");
  q.reliability = transport::Reliability::BestEffort;
  q.max_instances = 2;
  q.max_samples = 2;
  q.max_samples_per_instance = 1;
  auto r = p->create_reader<msg::VehicleState>(unique_topic("t"), q);
  auto w = p->create_writer<msg::VehicleState>(unique_topic("t"), reliable_qos(1, Durability::Volatile, "test::W"));
  for (uint32_t id = 1; id <= 3; ++id) w.write(sample(id, id));
  EXPECT_EQ(r.status().samples_rejected_total, 1);
  EXPECT_EQ(r.take().size(), 2u);
}

TEST(LocalBackend, WriterRefusesInstancesBeyondItsLimit) {
  auto p = local();
  auto q = reliable_qos(1, Durability::Volatile, "test::TwoInstances");
  q.max_instances = 2;
  auto w = p->create_writer<msg::VehicleState>(unique_topic("t"), q);
  w.write(sample(1, 0));
  w.write(sample(2, 0));
  w.write(sample(1, 1));
  EXPECT_THROW(w.write(sample(3, 0)), transport::TransportError);
}

TEST(LocalBackend, OneTopicOneType) {
  auto p = local();
  const auto q = reliable_qos(1, Durability::Volatile, "test::Q");
  auto w = p->create_writer<msg::VehicleState>(unique_topic("t"), q);
  try {
    p->create_reader<msg::PayloadState>(unique_topic("t"), q);
    FAIL();
  } catch (const transport::TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("tandem::msg::VehicleState"), std::string::npos) << e.what();
  }
}

TEST(LocalBackend, DomainsAreSeparate) {
  auto a = local(4);
  auto b = local(5);
  const auto q = reliable_qos(4, Durability::TransientLocal, "test::Q");
  auto w = a->create_writer<msg::VehicleState>(unique_topic("t"), q);
  w.write(sample(1, 0));
  auto r = b->create_reader<msg::VehicleState>(unique_topic("t"), q);
  EXPECT_EQ(r.status().matched_writers, 0);
  EXPECT_TRUE(r.take().empty());
  auto r_same = a->create_reader<msg::VehicleState>(unique_topic("t"), q);
  EXPECT_EQ(r_same.take().size(), 1u);
}

TEST(LocalBackend, TakeSinkMayWriteToTheBus) {
  auto p = local();
  const auto q = reliable_qos(8, Durability::Volatile, "test::Q");
  auto r_in = p->create_reader<msg::VehicleState>(unique_topic("in"), q);
  auto w_in = p->create_writer<msg::VehicleState>(unique_topic("in"), q);
  auto r_out = p->create_reader<msg::VehicleState>(unique_topic("out"), q);
  auto w_out = p->create_writer<msg::VehicleState>(unique_topic("out"), q);
  w_in.write(sample(1, 7));
  EXPECT_EQ(r_in.take_each([&](const msg::VehicleState& s) { w_out.write(s); }), 1u);
  auto got = r_out.take();
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].header.step, 7u);
}

TEST(LocalBackend, SamplesAreCopiesNotReferences) {
  auto p = local();
  const auto q = reliable_qos(8, Durability::Volatile, "test::Q");
  auto r = p->create_reader<msg::CableShape>(unique_topic("t"), q);
  auto w = p->create_writer<msg::CableShape>(unique_topic("t"), q);
  std::mt19937_64 rng(5);
  msg::CableShape s;
  transport::fill_random(s, rng);
  const msg::CableShape sent = s;
  w.write(s);
  s.p_world_m.clear();
  s.cable_count = 99;
  auto got = r.take();
  ASSERT_EQ(got.size(), 1u);
  EXPECT_TRUE(transport::bit_equal(got[0], sent));
}

}  // namespace
}  // namespace tandem::test
