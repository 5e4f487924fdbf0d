// Real publish/subscribe over the Cyclone backend for every topic type: random samples and
// samples at their IDL bounds arrive bit-exact, and the bytes Cyclone puts on the wire are the
// XCDR1 encoding of the project struct (checked against an independent serializer, so a
// converter that mixed up fields symmetrically would still fail).
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <iostream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "backends.hpp"
#include "cyclonedds_qos.hpp"
#include "cyclonedds_test_util.hpp"
#include "cyclonedds_types.hpp"
#include "dds/dds.h"
#include "dds/ddsi/ddsi_serdata.h"
#include "tandem/transport/random_sample.hpp"
#include "tandem/transport/vendor.hpp"
#include "test_domain.hpp"

namespace tandem {
namespace {

using namespace std::chrono_literals;
using namespace transport;

std::unique_ptr<Participant> participant(const std::string& name) { return cyctest::cyclone_participant(name); }

// A bare Cyclone reader that takes the serialized samples (dds_takecdr).
class CdrTap {
 public:
  CdrTap(const std::string& topic, const char* type_name, const QosProfile& qos) {
    participant_ = dds_create_participant(test::test_domain(), nullptr, nullptr);  // joins the domain
    const auto* type = cyclonedds::find_cyclone_type(type_name);
    topic_ = dds_create_topic(participant_, type->descriptor, topic.c_str(), nullptr, nullptr);
    reader_ = dds_create_reader(participant_, topic_, cyclonedds::make_dds_qos(qos, cyclonedds::EntityRole::Reader).get(),
                                nullptr);
  }
  ~CdrTap() { dds_delete(participant_); }
  bool ok() const { return participant_ > 0 && topic_ > 0 && reader_ > 0; }

  /// Serialized samples (encapsulation header included) taken so far.
  std::vector<std::vector<uint8_t>> take() {
    std::vector<std::vector<uint8_t>> out;
    ddsi_serdata* buf[16];
    dds_sample_info_t si[16];
    for (;;) {
      const dds_return_t n = dds_takecdr(reader_, buf, 16, si, DDS_ANY_STATE);
      if (n <= 0) break;
      for (int i = 0; i < n; ++i) {
        if (si[i].valid_data) {
          std::vector<uint8_t> bytes(ddsi_serdata_size(buf[i]));
          ddsi_serdata_to_ser(buf[i], 0, bytes.size(), bytes.data());
          out.push_back(std::move(bytes));
        }
        ddsi_serdata_unref(buf[i]);
      }
    }
    return out;
  }

 private:
  dds_entity_t participant_ = 0, topic_ = 0, reader_ = 0;
};

// Matches serialized `wire` against the XCDR1 encoding of one not-yet-matched expected sample.
bool match_wire(const std::vector<uint8_t>& wire, const std::vector<std::vector<uint8_t>>& expected,
                std::vector<bool>& used, std::string& why) {
  if (wire.size() < 4) {
    why = "shorter than the encapsulation header";
    return false;
  }
  // Encapsulation CDR_LE (0x0001, big-endian identifier), options carry the padding count.
  if (wire[0] != 0x00 || wire[1] != 0x01) {
    why = "encapsulation " + std::to_string(wire[0]) + "," + std::to_string(wire[1]) + " is not CDR_LE (XCDR1)";
    return false;
  }
  const std::size_t payload = wire.size() - 4;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    if (used[i]) continue;
    const auto& e = expected[i];
    if (payload < e.size() || payload - e.size() >= 4) continue;
    if (!std::equal(e.begin(), e.end(), wire.begin() + 4)) continue;
    bool zero_pad = true;
    for (std::size_t k = 4 + e.size(); k < wire.size(); ++k) zero_pad = zero_pad && wire[k] == 0;
    if (!zero_pad) continue;
    used[i] = true;
    return true;
  }
  why = "matches the XCDR1 encoding of no expected sample";
  return false;
}

template <class T>
void pubsub_every_field(int random_samples, std::size_t unbounded_len) {
  SCOPED_TRACE(T::kTypeName);
  const std::string topic = std::string("test/pubsub/") + (std::strrchr(T::kTypeName, ':') + 1);
  const QosProfile qos = cyctest::reliable_keep_all();
  auto pub = participant("pub");
  auto sub = participant("sub");
  auto w = pub->create_writer<T>(topic, qos);
  auto r = sub->create_reader<T>(topic, qos);
  CdrTap tap(topic, T::kTypeName, qos);
  ASSERT_TRUE(tap.ok());
  ASSERT_TRUE(cyctest::wait_until(pub->notifier(), 5s, [&] { return w.status().matched_readers == 2; }))
      << "matched " << w.status().matched_readers;

  std::mt19937_64 rng(std::hash<std::string>{}(T::kTypeName) ^ 0x5eed);
  std::vector<T> sent;
  for (int i = 0; i < random_samples; ++i) {
    T s{};
    transport::fill_random(s, rng);
    sent.push_back(s);
  }
  T big{};
  cyctest::fill_at_bound(big, rng, unbounded_len);
  sent.push_back(big);
  for (const T& s : sent) w.write(s);

  std::vector<T> got;
  ASSERT_TRUE(cyctest::wait_until(sub->notifier(), 10s, [&] {
    for (auto& s : r.take()) got.push_back(std::move(s));
    return got.size() >= sent.size();
  })) << "received " << got.size() << " of " << sent.size();
  std::this_thread::sleep_for(20ms);
  for (auto& s : r.take()) got.push_back(std::move(s));
  ASSERT_EQ(got.size(), sent.size());
  std::vector<bool> used(sent.size(), false);
  for (const T& g : got) {
    bool found = false;
    for (std::size_t i = 0; i < sent.size() && !found; ++i)
      if (!used[i] && transport::bit_equal(g, sent[i])) used[i] = found = true;
    ASSERT_TRUE(found) << "a received sample equals no sent sample";
  }

  std::vector<std::vector<uint8_t>> expected;
  for (const T& s : sent) {
    cyctest::Xcdr1 x;
    x.put(s);
    expected.push_back(x.bytes());
  }
  std::vector<std::vector<uint8_t>> wire;
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (wire.size() < sent.size() && std::chrono::steady_clock::now() < deadline) {
    for (auto& b : tap.take()) wire.push_back(std::move(b));
    std::this_thread::sleep_for(2ms);
  }
  ASSERT_EQ(wire.size(), sent.size());
  std::vector<bool> wire_used(sent.size(), false);
  for (const auto& b : wire) {
    std::string why;
    ASSERT_TRUE(match_wire(b, expected, wire_used, why)) << "serialized sample of " << b.size() << " bytes: " << why;
  }
}

TEST(CyclonePubSub, EveryTopicArrivesBitExactAndXcdr1OnTheWire) {
  cyctest::for_each_topic_type([](auto tag) {
    using T = typename decltype(tag)::type;
    pubsub_every_field<T>(/*random_samples=*/60, /*unbounded_len=*/20'000);
  });
}

TEST(CyclonePubSub, OverBoundWriteIsAnErrorAndTheWriterStaysUsable) {
  auto pp = participant("bounds");
  const QosProfile qos = cyctest::reliable_keep_all();
  auto w = pp->create_writer<msg::CableShape>("test/bounds", qos);
  auto r = pp->create_reader<msg::CableShape>("test/bounds", qos);
  msg::CableShape s{};
  s.p_world_m.resize(513);  // sequence<Vec3, 512>
  try {
    w.write(s);
    FAIL() << "an over-bound sequence was written";
  } catch (const TransportError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("cyclonedds"), std::string::npos) << m;
    EXPECT_NE(m.find("test/bounds"), std::string::npos) << m;
    EXPECT_NE(m.find("CableShape.p_world_m"), std::string::npos) << m;
    EXPECT_NE(m.find("512"), std::string::npos) << m;
  }
  s.p_world_m.resize(512);
  s.cable_count = 2;
  w.write(s);
  std::vector<msg::CableShape> got;
  ASSERT_TRUE(cyctest::wait_until(pp->notifier(), 5s, [&] {
    for (auto& g : r.take()) got.push_back(g);
    return !got.empty();
  }));
  ASSERT_EQ(got.size(), 1u) << "the rejected sample must not have been sent";
  EXPECT_EQ(got[0], s);
}

TEST(CyclonePubSub, NotifierIsSignalledOnDataAndTakeHonoursMaxSamples) {
  auto pub = participant("pub");
  auto sub = participant("sub");
  const QosProfile qos = cyctest::reliable_keep_all();
  auto w = pub->create_writer<msg::Progress>("test/notify", qos);
  auto r = sub->create_reader<msg::Progress>("test/notify", qos);
  ASSERT_TRUE(cyctest::wait_until(pub->notifier(), 5s, [&] { return w.status().matched_readers == 1; }));
  const uint64_t before = sub->notifier().generation();
  for (int i = 0; i < 10; ++i) {
    msg::Progress p{};
    p.component_id = 1;
    p.last_completed_step = i;
    w.write(p);
  }
  EXPECT_NE(sub->notifier().wait_for(before, 5s), before);
  std::size_t n = 0;
  ASSERT_TRUE(cyctest::wait_until(sub->notifier(), 5s, [&] {
    // max_samples = 3 per call: oldest first, never more than asked.
    const auto batch = r.take(3);
    EXPECT_LE(batch.size(), 3u);
    for (const auto& p : batch) EXPECT_EQ(p.last_completed_step, static_cast<int64_t>(n++));
    return n == 10;
  }));
}

TEST(CyclonePubSub, TopicsAreReusedPerNameAndATypeClashIsAnError) {
  auto pp = participant("topics");
  const QosProfile qos = cyctest::reliable_keep_all();
  auto w1 = pp->create_writer<msg::LoadForce>("test/reuse", qos);
  auto w2 = pp->create_writer<msg::LoadForce>("test/reuse", qos);
  auto r = pp->create_reader<msg::LoadForce>("test/reuse", qos);
  msg::LoadForce a{}, b{};
  a.vehicle_id = 1;
  b.vehicle_id = 2;
  w1.write(a);
  w2.write(b);
  std::vector<msg::LoadForce> got;
  ASSERT_TRUE(cyctest::wait_until(pp->notifier(), 5s, [&] {
    for (auto& g : r.take()) got.push_back(g);
    return got.size() == 2;
  }));
  try {
    pp->create_reader<msg::HookState>("test/reuse", qos);
    FAIL() << "a second type on the same topic name was accepted";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("tandem::msg::LoadForce"), std::string::npos) << e.what();
  }
  // A TopicSpec whose type does not match the sample type.
  EXPECT_THROW(pp->create_writer_erased(TopicSpec{"test/other", "tandem::msg::HookState"},
                                        TypeOps::of<msg::LoadForce>(), qos),
               TransportError);
}

TEST(CyclonePubSub, KeyedInstancesAreKeptApart) {
  auto pp = participant("keys");
  QosProfile q = cyctest::reliable_keep_all();
  q.history = HistoryKind::KeepLast;
  q.history_depth = 1;
  q.durability_service_depth = 1;
  auto w = pp->create_writer<msg::ObstacleTrack>("test/keys", q);
  // Written before the reader exists: the transient-local history keeps the last per instance.
  for (uint32_t src = 0; src < 3; ++src)
    for (uint32_t trk = 0; trk < 4; ++trk)
      for (int k = 0; k < 3; ++k) {
        msg::ObstacleTrack t{};
        t.source_id = src;
        t.track_id = trk;
        t.stamp_ns = k;
        w.write(t);
      }
  auto r = pp->create_reader<msg::ObstacleTrack>("test/keys", q);
  std::vector<msg::ObstacleTrack> got;
  ASSERT_TRUE(cyctest::wait_until(pp->notifier(), 5s, [&] {
    for (auto& g : r.take()) got.push_back(g);
    return got.size() >= 12;
  }));
  std::this_thread::sleep_for(50ms);
  for (auto& g : r.take()) got.push_back(g);
  ASSERT_EQ(got.size(), 12u);  // 3 sources x 4 tracks, the last sample of each
  for (const auto& t : got) EXPECT_EQ(t.stamp_ns, 2);
}

}  // namespace
}  // namespace tandem
