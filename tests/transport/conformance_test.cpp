// The transport conformance suite: the same QoS semantics checked on every vendor compiled
// into tandem_transport (available_vendors(): local, plus fastdds / cyclonedds once linked),
// and across vendor pairs in one process. Every wait is bounded; a test that would hang fails.
//
// Covered: keyed instances, reliable delivery of 10,000 samples with none lost, transient-local
// late joiners getting exactly the configured depth, incompatible QoS pairs that must not match
// (and their compatible counterparts that must), Notifier signalling, match counts, MANUAL_BY_TOPIC
// liveliness, deadlines, lifespan, and inconsistent QoS refused at creation.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <map>
#include <random>
#include <thread>

#include "tandem/msg/messages.hpp"
#include "tandem/transport/qos_loader.hpp"
#include "tandem/transport/qos_rules.hpp"
#include "tandem/transport/random_sample.hpp"
#include "tandem/transport/topics.hpp"
#include "tandem/transport/vendor.hpp"
#include "transport_test_util.hpp"

namespace tandem::test {
namespace {

using namespace std::chrono_literals;
using transport::Durability;
using transport::QosProfile;
using transport::Vendor;
using msg::VehicleState;

// Sample `i` of a seeded stream, with the given instance key and step = i.
VehicleState vehicle_sample(uint64_t seed, uint64_t i, uint32_t vehicle_id) {
  std::mt19937_64 rng(seed * 1'000'003ull + i);
  VehicleState s;
  transport::fill_random(s, rng);
  s.vehicle_id = vehicle_id;
  s.header.step = i;
  return s;
}

class Conformance : public testing::TestWithParam<Vendor> {
 protected:
  std::unique_ptr<transport::Participant> participant(const std::string& name) {
    return make_test_participant(GetParam(), name);
  }
};

// Takes from `r` until `n` samples arrived or `timeout` passed.
template <class T>
std::vector<T> take_until(transport::Reader<T>& r, std::size_t n, std::chrono::milliseconds timeout) {
  std::vector<T> got;
  wait_until(
      [&] {
        for (auto& s : r.take()) got.push_back(std::move(s));
        return got.size() >= n;
      },
      timeout);
  return got;
}

template <class T>
void wait_matched(transport::Writer<T>& w, transport::Reader<T>& r) {
  ASSERT_TRUE(wait_until([&] { return w.status().matched_readers >= 1 && r.status().matched_writers >= 1; }, 10s))
      << "writer and reader did not match within 10 s (writer matched_readers=" << w.status().matched_readers
      << ", reader matched_writers=" << r.status().matched_writers << ")";
}

TEST_P(Conformance, KeyedInstancesLateJoinerGetsLatestSamplePerInstance) {
  auto pw = participant("keyed_writer");
  auto pr = participant("keyed_reader");
  const QosProfile q = reliable_qos(1, Durability::TransientLocal, "test::KeyedLast1");
  auto w = pw->create_writer<VehicleState>(unique_topic("state"), q);
  std::map<uint32_t, VehicleState> last;
  for (uint64_t round = 0; round < 3; ++round) {
    for (uint32_t id = 1; id <= 4; ++id) {
      const VehicleState s = vehicle_sample(11, round * 10 + id, id);
      w.write(s);
      last[id] = s;
    }
  }
  auto r = pr->create_reader<VehicleState>(unique_topic("state"), q);
  auto got = take_until(r, 4, 10s);
  std::this_thread::sleep_for(300ms);  // anything beyond one per instance would arrive now
  for (auto& s : r.take()) got.push_back(s);
  ASSERT_EQ(got.size(), 4u) << "a KEEP_LAST 1 late joiner must get exactly one sample per instance";
  std::map<uint32_t, int> seen;
  for (const auto& s : got) {
    ++seen[s.vehicle_id];
    ASSERT_TRUE(last.count(s.vehicle_id)) << "unknown instance " << s.vehicle_id;
    EXPECT_TRUE(transport::bit_equal(s, last[s.vehicle_id])) << "instance " << s.vehicle_id << " is not its last written sample";
  }
  EXPECT_EQ(seen.size(), 4u);
}

TEST_P(Conformance, KeyedInstancesLiveDeliveryKeepsOrderPerInstance) {
  auto pw = participant("keyed_writer");
  auto pr = participant("keyed_reader");
  const QosProfile q = reliable_qos(16, Durability::Volatile, "test::Keyed16");
  auto r = pr->create_reader<VehicleState>(unique_topic("state"), q);
  auto w = pw->create_writer<VehicleState>(unique_topic("state"), q);
  wait_matched(w, r);
  std::map<uint32_t, std::vector<VehicleState>> sent;
  for (uint64_t i = 0; i < 32; ++i) {
    const uint32_t id = static_cast<uint32_t>(i % 4 + 1);
    sent[id].push_back(vehicle_sample(12, i, id));
    w.write(sent[id].back());
  }
  auto got = take_until(r, 32, 10s);
  ASSERT_EQ(got.size(), 32u);
  std::map<uint32_t, std::size_t> next;
  for (const auto& s : got) {
    ASSERT_TRUE(sent.count(s.vehicle_id));
    const std::size_t k = next[s.vehicle_id]++;
    ASSERT_LT(k, sent[s.vehicle_id].size());
    EXPECT_TRUE(transport::bit_equal(s, sent[s.vehicle_id][k])) << "instance " << s.vehicle_id << " sample " << k << " out of order or altered";
  }
}

TEST_P(Conformance, ReliableKeepAllDeliversTenThousandSamplesNoneLost) {
  constexpr uint64_t kCount = 10'000;
  auto pw = participant("bulk_writer");
  auto pr = participant("bulk_reader");
  QosProfile q = reliable_qos(1, Durability::Volatile, "test::KeepAll");
  q.history = transport::HistoryKind::KeepAll;
  q.max_blocking_time_ns = 2'000'000'000;  // a KEEP_ALL writer may wait for acknowledgements
  auto r = pr->create_reader<VehicleState>(unique_topic("bulk"), q);
  auto w = pw->create_writer<VehicleState>(unique_topic("bulk"), q);
  wait_matched(w, r);

  std::vector<uint64_t> steps;
  std::atomic<bool> stop{false};
  std::size_t altered = 0;
  std::thread taker([&] {
    const auto until = std::chrono::steady_clock::now() + 60s;
    while (!stop && steps.size() < kCount && std::chrono::steady_clock::now() < until) {
      r.take_each([&](const VehicleState& s) {
        if (!transport::bit_equal(s, vehicle_sample(13, s.header.step, 1))) ++altered;
        steps.push_back(s.header.step);
      });
      std::this_thread::sleep_for(1ms);
    }
  });
  std::string write_error;
  try {
    for (uint64_t i = 0; i < kCount; ++i) w.write(vehicle_sample(13, i, 1));
  } catch (const std::exception& e) {
    write_error = e.what();
  }
  if (!write_error.empty()) stop = true;
  taker.join();
  ASSERT_TRUE(write_error.empty()) << write_error;
  ASSERT_EQ(steps.size(), kCount) << "samples lost";
  for (uint64_t i = 0; i < kCount; ++i) ASSERT_EQ(steps[i], i) << "sample " << i << " out of order";
  EXPECT_EQ(altered, 0u);
}

TEST_P(Conformance, TransientLocalLateJoinerGetsExactlyTheConfiguredDepth) {
  constexpr int32_t kDepth = 5;
  auto pw = participant("tl_writer");
  auto pr = participant("tl_reader");
  const QosProfile q = reliable_qos(kDepth, Durability::TransientLocal, "test::TL5");
  auto w = pw->create_writer<VehicleState>(unique_topic("tl"), q);
  for (uint64_t i = 0; i < 12; ++i) {
    w.write(vehicle_sample(14, i, 1));
    w.write(vehicle_sample(14, 100 + i, 2));
  }
  auto r = pr->create_reader<VehicleState>(unique_topic("tl"), q);
  auto got = take_until(r, 2 * kDepth, 10s);
  std::this_thread::sleep_for(300ms);
  for (auto& s : r.take()) got.push_back(s);
  ASSERT_EQ(got.size(), static_cast<std::size_t>(2 * kDepth)) << "late joiner must get " << kDepth << " per instance";
  std::map<uint32_t, std::vector<uint64_t>> steps;
  for (const auto& s : got) {
    steps[s.vehicle_id].push_back(s.header.step);
    EXPECT_TRUE(transport::bit_equal(s, vehicle_sample(14, s.header.step, s.vehicle_id)));
  }
  EXPECT_EQ(steps[1], (std::vector<uint64_t>{7, 8, 9, 10, 11}));
  EXPECT_EQ(steps[2], (std::vector<uint64_t>{107, 108, 109, 110, 111}));
}

TEST_P(Conformance, TransientLocalLateJoinerGetsTheLockstepFrameDepth) {
  const QosProfile& q = transport::default_qos_profiles().at("lockstep::Frame");
  const std::size_t depth = static_cast<std::size_t>(q.history_depth);
  auto pw = participant("frame_writer");
  auto pr = participant("frame_reader");
  auto w = pw->create_writer<VehicleState>(unique_topic("frames"), q);
  for (uint64_t i = 0; i < depth + 6; ++i) w.write(vehicle_sample(15, i, 1));
  auto r = pr->create_reader<VehicleState>(unique_topic("frames"), q);
  auto got = take_until(r, depth, 10s);
  std::this_thread::sleep_for(300ms);
  for (auto& s : r.take()) got.push_back(s);
  ASSERT_EQ(got.size(), depth) << "lockstep::Frame late joiner must get exactly history depth " << depth;
  for (std::size_t k = 0; k < got.size(); ++k) EXPECT_EQ(got[k].header.step, 6 + k);
}

struct QosPair {
  const char* name;
  QosProfile writer;
  QosProfile reader;
};

std::vector<QosPair> incompatible_pairs() {
  auto base = [] { return reliable_qos(4, Durability::Volatile, "test::Base"); };
  std::vector<QosPair> v;
  {
    QosPair p{"reliability", base(), base()};
    p.writer.reliability = transport::Reliability::BestEffort;
    v.push_back(p);
  }
  {
    QosPair p{"durability", base(), base()};
    p.reader.durability = Durability::TransientLocal;
    v.push_back(p);
  }
  {
    QosPair p{"deadline", base(), base()};
    p.writer.deadline_ns = 200'000'000;
    p.reader.deadline_ns = 100'000'000;
    v.push_back(p);
  }
  {
    QosPair p{"liveliness_kind", base(), base()};
    p.reader.liveliness = transport::LivelinessKind::ManualByTopic;
    p.reader.liveliness_lease_ns = 1'000'000'000;
    p.writer.liveliness_lease_ns = 1'000'000'000;
    v.push_back(p);
  }
  {
    QosPair p{"liveliness_lease", base(), base()};
    p.writer.liveliness_lease_ns = 2'000'000'000;
    p.reader.liveliness_lease_ns = 1'000'000'000;
    v.push_back(p);
  }
  return v;
}

// The same pairs with writer and reader swapped: request <= offer, so they must match.
std::vector<QosPair> compatible_pairs() {
  std::vector<QosPair> v;
  for (auto p : incompatible_pairs()) {
    std::swap(p.writer, p.reader);
    v.push_back(p);
  }
  return v;
}

class QosMatching : public testing::TestWithParam<std::tuple<Vendor, int>> {};

TEST_P(QosMatching, IncompatiblePairDoesNotMatchAndCountsIt) {
  const auto [vendor, index] = GetParam();
  const QosPair pair = incompatible_pairs().at(index);
  ASSERT_TRUE(transport::rxo_mismatch(pair.writer, pair.reader)) << "the test pair itself must be incompatible";
  auto pw = make_test_participant(vendor, "incompatible_writer");
  auto pr = make_test_participant(vendor, "incompatible_reader");
  auto r = pr->create_reader<VehicleState>(unique_topic("x"), pair.reader);
  auto w = pw->create_writer<VehicleState>(unique_topic("x"), pair.writer);
  EXPECT_TRUE(wait_until([&] { return w.status().incompatible_qos_total >= 1 && r.status().incompatible_qos_total >= 1; },
                         10s))
      << pair.name << ": incompatible_qos not counted on both sides (writer " << w.status().incompatible_qos_total
      << ", reader " << r.status().incompatible_qos_total << ")";
  for (uint64_t i = 0; i < 3; ++i) w.write(vehicle_sample(16, i, 1));
  std::this_thread::sleep_for(500ms);
  EXPECT_EQ(w.status().matched_readers, 0) << pair.name;
  EXPECT_EQ(r.status().matched_writers, 0) << pair.name;
  EXPECT_TRUE(r.take().empty()) << pair.name << ": samples crossed an incompatible pair";
}

TEST_P(QosMatching, CompatibleCounterpartMatchesAndDelivers) {
  const auto [vendor, index] = GetParam();
  const QosPair pair = compatible_pairs().at(index);
  ASSERT_FALSE(transport::rxo_mismatch(pair.writer, pair.reader)) << *transport::rxo_mismatch(pair.writer, pair.reader);
  auto pw = make_test_participant(vendor, "compatible_writer");
  auto pr = make_test_participant(vendor, "compatible_reader");
  auto r = pr->create_reader<VehicleState>(unique_topic("x"), pair.reader);
  auto w = pw->create_writer<VehicleState>(unique_topic("x"), pair.writer);
  wait_matched(w, r);
  EXPECT_EQ(w.status().incompatible_qos_total, 0);
  EXPECT_EQ(r.status().incompatible_qos_total, 0);
  // Best-effort pairs may drop a sample, so write until one arrives (bounded).
  std::vector<VehicleState> got;
  wait_until(
      [&] {
        w.write(vehicle_sample(17, 0, 1));
        std::this_thread::sleep_for(20ms);
        got = r.take();
        return !got.empty();
      },
      5s);
  ASSERT_FALSE(got.empty()) << pair.name;
  EXPECT_TRUE(transport::bit_equal(got[0], vehicle_sample(17, 0, 1)));
}

std::string qos_matching_name(const testing::TestParamInfo<std::tuple<Vendor, int>>& info) {
  return std::string(transport::to_string(std::get<0>(info.param))) + "_" +
         incompatible_pairs().at(std::get<1>(info.param)).name;
}

// Partitions (a publisher/subscriber policy, here per writer and reader): a writer in
// "vehicle-1" reaches a reader of {"", "vehicle-*"} (the readers of a partitioned topic) and no
// reader of the default partition or of "vehicle-2"; a writer of the default partition reaches
// the {"", "vehicle-*"} reader and the default one. The vendors' own matching decides.
void check_partition_matching(transport::Participant& pw, transport::Participant& pr, const std::string& topic) {
  QosProfile q = reliable_qos(8, Durability::Volatile, "test::Partitions");
  QosProfile all = q, none = q, v1 = q, v2 = q;
  all.partitions = {"", "vehicle-*"};
  v1.partitions = {"vehicle-1"};
  v2.partitions = {"vehicle-2"};
  auto r_all = pr.create_reader<VehicleState>(topic, all);
  auto r_none = pr.create_reader<VehicleState>(topic, none);
  auto r_v2 = pr.create_reader<VehicleState>(topic, v2);
  auto w1 = pw.create_writer<VehicleState>(topic, v1);
  auto w0 = pw.create_writer<VehicleState>(topic, none);
  EXPECT_EQ(r_all.qos_readback().partitions, all.partitions);
  EXPECT_EQ(w1.qos_readback().partitions, v1.partitions);
  EXPECT_TRUE(w0.qos_readback().partitions.empty());
  ASSERT_TRUE(wait_until([&] {
    return r_all.status().matched_writers == 2 && r_none.status().matched_writers == 1 &&
           w1.status().matched_readers == 1 && w0.status().matched_readers == 2;
  }, 10s)) << "r_all matched " << r_all.status().matched_writers << " of 2, r_none " << r_none.status().matched_writers
           << " of 1, w1 " << w1.status().matched_readers << " of 1, w0 " << w0.status().matched_readers << " of 2";
  w1.write(vehicle_sample(31, 0, 1));
  w0.write(vehicle_sample(31, 1, 5));
  auto got_all = take_until(r_all, 2, 10s);
  auto got_none = take_until(r_none, 1, 10s);
  ASSERT_EQ(got_all.size(), 2u);
  ASSERT_EQ(got_none.size(), 1u);
  EXPECT_EQ(got_none[0].vehicle_id, 5u);
  EXPECT_TRUE(r_v2.take().empty());
  EXPECT_EQ(r_v2.status().matched_writers, 0);
  // (Not compared: incompatible_qos. Cyclone 0.10 counts a partition mismatch as a requested
  // incompatible QoS, PARTITION; Fast DDS 2.9.1 and the local bus do not.)
}

TEST_P(Conformance, PartitionsMatchAsDdsSays) {
  auto pw = participant("part_writer");
  auto pr = participant("part_reader");
  check_partition_matching(*pw, *pr, unique_topic("part"));
}

TEST_P(Conformance, NotifierSignalsMatchAndData) {
  auto pw = participant("notify_writer");
  auto pr = participant("notify_reader");
  const QosProfile q = reliable_qos(4, Durability::Volatile, "test::Notify");
  auto r = pr->create_reader<VehicleState>(unique_topic("n"), q);
  const uint64_t g0 = pr->notifier().generation();
  auto w = pw->create_writer<VehicleState>(unique_topic("n"), q);
  EXPECT_TRUE(wait_until([&] { return pr->notifier().generation() != g0; }, 10s)) << "no signal on match";
  wait_matched(w, r);
  const uint64_t g1 = pr->notifier().generation();
  w.write(vehicle_sample(18, 0, 1));
  EXPECT_NE(pr->notifier().wait_for(g1, 10s), g1) << "no signal on data";
  auto got = take_until(r, 1, 5s);
  ASSERT_EQ(got.size(), 1u);
}

TEST_P(Conformance, MatchCountsFollowTheWriter) {
  auto pw = participant("count_writer");
  auto pr = participant("count_reader");
  const QosProfile q = reliable_qos(4, Durability::Volatile, "test::Count");
  auto r = pr->create_reader<VehicleState>(unique_topic("c"), q);
  {
    auto w = pw->create_writer<VehicleState>(unique_topic("c"), q);
    wait_matched(w, r);
    EXPECT_EQ(r.status().matched_writers, 1);
    EXPECT_EQ(r.status().alive_writers, 1);
  }
  EXPECT_TRUE(wait_until([&] { return r.status().matched_writers == 0; }, 10s)) << "writer removal not seen";
}

TEST_P(Conformance, ManualByTopicLivelinessLapsesAndRecovers) {
  auto pw = participant("live_writer");
  auto pr = participant("live_reader");
  QosProfile q = reliable_qos(4, Durability::Volatile, "test::Manual");
  q.liveliness = transport::LivelinessKind::ManualByTopic;
  q.liveliness_lease_ns = 300'000'000;
  auto r = pr->create_reader<VehicleState>(unique_topic("l"), q);
  auto w = pw->create_writer<VehicleState>(unique_topic("l"), q);
  wait_matched(w, r);
  w.write(vehicle_sample(19, 0, 1));
  EXPECT_TRUE(wait_until([&] { return r.status().alive_writers == 1; }, 5s)) << "writer not alive after writing";
  EXPECT_TRUE(wait_until([&] { return r.status().alive_writers == 0 && r.status().not_alive_writers_total >= 1; }, 5s))
      << "silent MANUAL_BY_TOPIC writer still alive (alive=" << r.status().alive_writers
      << ", not_alive_total=" << r.status().not_alive_writers_total << ")";
  EXPECT_TRUE(wait_until([&] { return w.status().liveliness_lost_total >= 1; }, 5s)) << "writer did not count liveliness lost";
  // Recovery by writing. (Recovery by assert_liveliness alone is not portable: Cyclone 0.10
  // renews the lease of a lapsed writer but does not mark it alive again until it writes,
  // see components/runtime/transports/cyclonedds/src/cyclonedds_participant.cpp.)
  w.write(vehicle_sample(19, 1, 1));
  EXPECT_TRUE(wait_until([&] { return r.status().alive_writers == 1; }, 5s)) << "writing did not revive the writer";
}

TEST_P(Conformance, AssertLivelinessKeepsASilentWriterAlive) {
  auto pw = participant("assert_writer");
  auto pr = participant("assert_reader");
  QosProfile q = reliable_qos(4, Durability::Volatile, "test::ManualAsserted");
  q.liveliness = transport::LivelinessKind::ManualByTopic;
  q.liveliness_lease_ns = 500'000'000;
  auto r = pr->create_reader<VehicleState>(unique_topic("a"), q);
  auto w = pw->create_writer<VehicleState>(unique_topic("a"), q);
  wait_matched(w, r);
  w.write(vehicle_sample(24, 0, 1));
  ASSERT_TRUE(wait_until([&] { return r.status().alive_writers == 1; }, 5s));
  const int32_t lost_before = r.status().not_alive_writers_total;
  // 1.5 s = three leases without a write, asserting every 100 ms.
  for (int i = 0; i < 15; ++i) {
    w.assert_liveliness();
    std::this_thread::sleep_for(100ms);
  }
  EXPECT_EQ(r.status().alive_writers, 1);
  EXPECT_EQ(r.status().not_alive_writers_total, lost_before) << "the writer lapsed although it asserted its liveliness";
  EXPECT_EQ(w.status().liveliness_lost_total, 0);
}

TEST_P(Conformance, DeadlineMissesAreCountedOnBothSides) {
  auto pw = participant("deadline_writer");
  auto pr = participant("deadline_reader");
  QosProfile q = reliable_qos(4, Durability::Volatile, "test::Deadline");
  q.deadline_ns = 100'000'000;
  auto r = pr->create_reader<VehicleState>(unique_topic("d"), q);
  auto w = pw->create_writer<VehicleState>(unique_topic("d"), q);
  wait_matched(w, r);
  w.write(vehicle_sample(20, 0, 1));
  ASSERT_EQ(take_until(r, 1, 5s).size(), 1u);
  EXPECT_TRUE(wait_until([&] { return r.status().deadline_missed_total >= 2 && w.status().deadline_missed_total >= 2; }, 5s))
      << "reader missed " << r.status().deadline_missed_total << ", writer missed " << w.status().deadline_missed_total;
}

TEST_P(Conformance, LifespanExpiresUntakenSamples) {
  auto pw = participant("lifespan_writer");
  auto pr = participant("lifespan_reader");
  QosProfile q = reliable_qos(8, Durability::Volatile, "test::Lifespan");
  q.lifespan_ns = 200'000'000;
  auto r = pr->create_reader<VehicleState>(unique_topic("s"), q);
  auto w = pw->create_writer<VehicleState>(unique_topic("s"), q);
  wait_matched(w, r);
  w.write(vehicle_sample(21, 0, 1));
  EXPECT_EQ(take_until(r, 1, 5s).size(), 1u) << "a fresh sample must arrive";
  for (uint64_t i = 1; i <= 3; ++i) w.write(vehicle_sample(21, i, 1));
  std::this_thread::sleep_for(700ms);
  EXPECT_TRUE(r.take().empty()) << "samples older than their lifespan were delivered";
}

// The async State profile keeps one sample per instance; a recorder's reader of it
// (transport::recording_reader_qos) keeps every sample that arrived while it did not take. The
// writer's lifespan is lifted here so that only the history decides (the next test is lifespan).
QosProfile async_state_qos() {
  return transport::default_topic_table().qos("tandem/vehicle_state", transport::RunMode::Async,
                                              transport::default_qos_profiles());
}

// A writer of profile `q` and two readers of one topic: the profile's own and a recorder's.
struct PlainAndRecordingReader {
  PlainAndRecordingReader(Vendor vendor, const QosProfile& q, const std::string& topic)
      : pw(make_test_participant(vendor, "recording_writer")),
        pr(make_test_participant(vendor, "recording_readers")),
        plain(pr->create_reader<VehicleState>(topic, q)),
        deep(pr->create_reader<VehicleState>(topic, transport::recording_reader_qos(q, 1000))),
        w(pw->create_writer<VehicleState>(topic, q)) {}
  bool matched() {
    return wait_until([&] { return w.status().matched_readers >= 2 && deep.status().matched_writers >= 1; }, 10s);
  }
  std::unique_ptr<transport::Participant> pw, pr;
  transport::Reader<VehicleState> plain, deep;
  transport::Writer<VehicleState> w;
};

TEST_P(Conformance, RecordingReaderKeepsTheBurstADepthOneReaderOverwrites) {
  QosProfile q = async_state_qos();
  ASSERT_EQ(q.history_depth, 1) << "the async State profile changed: this test needs a depth-1 stream";
  q.lifespan_ns = transport::kInfiniteNs;
  PlainAndRecordingReader e(GetParam(), q, unique_topic("s"));
  ASSERT_TRUE(e.matched()) << "the recording reader's QoS must still match the profile's writer";
  constexpr uint64_t kBurst = 200;
  for (uint64_t i = 0; i < kBurst; ++i) e.w.write(vehicle_sample(31, i, 1));
  std::this_thread::sleep_for(100ms);  // neither reader takes while the burst arrives
  const std::vector<VehicleState> got = take_until(e.deep, kBurst, 5s);
  ASSERT_EQ(got.size(), kBurst) << "the recording reader lost samples of an untaken burst";
  for (uint64_t i = 0; i < kBurst; ++i) ASSERT_EQ(got[i].header.step, i) << "out of order at " << i;
  const std::vector<VehicleState> newest = take_until(e.plain, 1, 5s);
  ASSERT_EQ(newest.size(), 1u) << "the control: a depth-1 reader keeps the newest sample only";
  EXPECT_EQ(newest[0].header.step, kBurst - 1);
}

// Who applies a lifespan differs: Fast DDS 2.9 (on arrival) and the local backend (at take)
// expire a sample by the reader's own lifespan, so a recorder's reader keeps what the writer's
// 100 ms lifespan would drop; Cyclone 0.10 by the writer's, so there a recorder more than a
// lifespan behind loses the sample whatever its reader says.
TEST_P(Conformance, RecordingReaderLifespanIsTheReadersExceptOnCyclone) {
  const QosProfile q = async_state_qos();
  ASSERT_LT(q.lifespan_ns, 200'000'000) << "the async State profile's lifespan changed";
  PlainAndRecordingReader e(GetParam(), q, unique_topic("s"));
  ASSERT_TRUE(e.matched());
  for (uint64_t i = 0; i < 20; ++i) e.w.write(vehicle_sample(32, i, 1));
  std::this_thread::sleep_for(std::chrono::nanoseconds(q.lifespan_ns) + 300ms);
  EXPECT_TRUE(e.plain.take().empty()) << "a sample older than the profile's lifespan was delivered";
  const std::size_t kept = e.deep.take().size();
  if (GetParam() == Vendor::CycloneDds)
    EXPECT_EQ(kept, 0u) << "Cyclone: the writer's lifespan should expire the samples in every reader";
  else
    EXPECT_EQ(kept, 20u) << "the recording reader (infinite lifespan) should keep every sample";
}

TEST_P(Conformance, InconsistentQosIsRefusedAtCreation) {
  auto p = participant("inconsistent");
  QosProfile zero_depth = reliable_qos(1, Durability::Volatile, "test::ZeroDepth");
  zero_depth.history_depth = 0;
  EXPECT_THROW(p->create_writer<VehicleState>(unique_topic("z"), zero_depth), transport::TransportError);
  EXPECT_THROW(p->create_reader<VehicleState>(unique_topic("z"), zero_depth), transport::TransportError);
  QosProfile over = reliable_qos(8, Durability::Volatile, "test::DepthOverLimit");
  over.max_samples_per_instance = 4;
  over.max_samples = 16;
  over.max_instances = 4;
  EXPECT_THROW(p->create_writer<VehicleState>(unique_topic("o"), over), transport::TransportError);
  EXPECT_THROW(p->create_reader<VehicleState>(unique_topic("o"), over), transport::TransportError);
}

INSTANTIATE_TEST_SUITE_P(Vendors, Conformance, testing::ValuesIn(transport::available_vendors()), VendorParamName{});
INSTANTIATE_TEST_SUITE_P(Vendors, QosMatching,
                         testing::Combine(testing::ValuesIn(transport::available_vendors()),
                                          testing::Range(0, static_cast<int>(incompatible_pairs().size()))),
                         qos_matching_name);

// --- across vendors, in one process (Fast DDS -> Cyclone and back) ------------------------

std::vector<std::pair<Vendor, Vendor>> cross_pairs() {
  std::vector<std::pair<Vendor, Vendor>> out;
  for (Vendor a : transport::available_vendors())
    for (Vendor b : transport::available_vendors())
      if (a != b && a != Vendor::Local && b != Vendor::Local) out.emplace_back(a, b);
  return out;
}

class CrossVendor : public testing::TestWithParam<std::pair<Vendor, Vendor>> {};
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(CrossVendor);

TEST_P(CrossVendor, TransientLocalLateJoinerGetsExactlyTheConfiguredDepth) {
  const auto [wv, rv] = GetParam();
  auto pw = make_test_participant(wv, "cross_tl_writer");
  auto pr = make_test_participant(rv, "cross_tl_reader");
  const QosProfile q = reliable_qos(5, Durability::TransientLocal, "test::TL5");
  auto w = pw->create_writer<VehicleState>(unique_topic("tl"), q);
  for (uint64_t i = 0; i < 12; ++i) w.write(vehicle_sample(22, i, 3));
  auto r = pr->create_reader<VehicleState>(unique_topic("tl"), q);
  auto got = take_until(r, 5, 15s);
  std::this_thread::sleep_for(300ms);
  for (auto& s : r.take()) got.push_back(s);
  ASSERT_EQ(got.size(), 5u);
  for (std::size_t k = 0; k < got.size(); ++k) {
    EXPECT_EQ(got[k].header.step, 7 + k);
    EXPECT_TRUE(transport::bit_equal(got[k], vehicle_sample(22, 7 + k, 3)));
  }
}

TEST_P(CrossVendor, ReliableKeepAllDeliversAThousandSamplesNoneLost) {
  const auto [wv, rv] = GetParam();
  auto pw = make_test_participant(wv, "cross_bulk_writer");
  auto pr = make_test_participant(rv, "cross_bulk_reader");
  QosProfile q = reliable_qos(1, Durability::Volatile, "test::KeepAll");
  q.history = transport::HistoryKind::KeepAll;
  q.max_blocking_time_ns = 2'000'000'000;
  auto r = pr->create_reader<VehicleState>(unique_topic("bulk"), q);
  auto w = pw->create_writer<VehicleState>(unique_topic("bulk"), q);
  wait_matched(w, r);
  for (uint64_t i = 0; i < 1000; ++i) w.write(vehicle_sample(23, i, 1));
  auto got = take_until(r, 1000, 30s);
  ASSERT_EQ(got.size(), 1000u);
  for (uint64_t i = 0; i < 1000; ++i) {
    ASSERT_EQ(got[i].header.step, i);
    ASSERT_TRUE(transport::bit_equal(got[i], vehicle_sample(23, i, 1)));
  }
}

TEST_P(CrossVendor, IncompatibleReliabilityDoesNotMatch) {
  const auto [wv, rv] = GetParam();
  const QosPair pair = incompatible_pairs().at(0);
  auto pw = make_test_participant(wv, "cross_incompatible_writer");
  auto pr = make_test_participant(rv, "cross_incompatible_reader");
  auto r = pr->create_reader<VehicleState>(unique_topic("x"), pair.reader);
  auto w = pw->create_writer<VehicleState>(unique_topic("x"), pair.writer);
  EXPECT_TRUE(wait_until([&] { return w.status().incompatible_qos_total >= 1 && r.status().incompatible_qos_total >= 1; },
                         15s))
      << "writer " << w.status().incompatible_qos_total << ", reader " << r.status().incompatible_qos_total;
  EXPECT_EQ(w.status().matched_readers, 0);
  EXPECT_EQ(r.status().matched_writers, 0);
}

TEST_P(CrossVendor, PartitionsMatchAsDdsSays) {
  const auto [wv, rv] = GetParam();
  auto pw = make_test_participant(wv, "cross_part_writer");
  auto pr = make_test_participant(rv, "cross_part_reader");
  check_partition_matching(*pw, *pr, unique_topic("part"));
}

INSTANTIATE_TEST_SUITE_P(Pairs, CrossVendor, testing::ValuesIn(cross_pairs()),
                         [](const testing::TestParamInfo<std::pair<Vendor, Vendor>>& info) {
                           return std::string(transport::to_string(info.param.first)) + "_to_" +
                                  transport::to_string(info.param.second);
                         });

}  // namespace
}  // namespace tandem::test
