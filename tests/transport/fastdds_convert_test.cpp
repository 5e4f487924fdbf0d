// Fast DDS converters and type registry, without a network: for every topic type, random
// project samples go project struct -> fastddsgen class -> CDR (the type's own serialize) ->
// fastddsgen class -> project struct and must come back bit-exact; the same for maximum-size
// samples (every bounded sequence and string at its IDL bound). Also checks the registry's wire
// names against idl/topics.json's types, the XCDR1 encapsulation, and the instance keys.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <tuple>

#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>

#include "fastdds_test_util.hpp"
#include "tandem/msg/messages.hpp"
#include "tandem/transport/random_sample.hpp"
#include "tandem_fastdds_registry.hpp"

namespace {

using namespace tandem;
using eprosima::fastdds::dds::TopicDataType;
using eprosima::fastrtps::rtps::InstanceHandle_t;
using eprosima::fastrtps::rtps::SerializedPayload_t;
using transport::fastdds_gen::TypeEntry;

constexpr int kRandomSamplesPerType = 300;

template <class T>
const TypeEntry& entry_of() {
  const TypeEntry* e = transport::fastdds_gen::find_type(T::kTypeName);
  if (e == nullptr) throw std::runtime_error(std::string("no registry entry for ") + T::kTypeName);
  return *e;
}

struct FastSample {
  const TypeEntry& entry;
  void* p;
  explicit FastSample(const TypeEntry& e) : entry(e), p(e.new_fast()) {}
  ~FastSample() { entry.delete_fast(p); }
};

// project -> fast -> CDR -> fast -> project. Returns the CDR bytes for further checks.
template <class T>
std::vector<uint8_t> round_trip(const T& in, T& out, TopicDataType& type) {
  const TypeEntry& e = entry_of<T>();
  FastSample a(e), b(e);
  e.to_fast(&in, a.p);
  const uint32_t size = type.getSerializedSizeProvider(a.p)();
  SerializedPayload_t payload(size);
  if (!type.serialize(a.p, &payload)) throw std::runtime_error("serialize failed");
  if (!type.deserialize(&payload, b.p)) throw std::runtime_error("deserialize failed");
  e.from_fast(b.p, &out);
  return std::vector<uint8_t>(payload.data, payload.data + payload.length);
}

template <class T>
void check_type(std::mt19937_64& rng) {
  SCOPED_TRACE(T::kTypeName);
  const TypeEntry& e = entry_of<T>();
  std::unique_ptr<TopicDataType> type(e.make_type());
  EXPECT_EQ(type->getName(), std::string(T::kTypeName)) << "registered under the wire name, not the wrapped class";

  for (int i = 0; i < kRandomSamplesPerType; ++i) {
    T in{}, out{};
    transport::fill_random(in, rng);
    ASSERT_EQ(e.check_project(&in), "") << "fill_random stays within the IDL bounds";
    const auto cdr = round_trip(in, out, *type);
    ASSERT_TRUE(transport::bit_equal(in, out)) << "sample " << i << " changed in the round trip";
    // XCDR1, little endian: encapsulation 0x0001 (dds-runtime.md A.2.6).
    ASSERT_GE(cdr.size(), 4u);
    EXPECT_EQ(cdr[0], 0x00);
    EXPECT_EQ(cdr[1], 0x01);
  }

  // Largest samples the IDL allows (sequences and strings exactly at their bounds).
  for (int i = 0; i < 3; ++i) {
    T in{}, out{};
    test::fill_max(in, rng);
    ASSERT_EQ(e.check_project(&in), "");
    round_trip(in, out, *type);
    ASSERT_TRUE(transport::bit_equal(in, out)) << "maximum-size sample " << i << " changed in the round trip";
  }

  // Keys: equal keys give equal instance handles, different keys different ones.
  if constexpr (T::kKeyed) {
    EXPECT_TRUE(e.keyed);
    FastSample a(e), b(e);
    T x{}, y{};
    transport::fill_random(x, rng);
    transport::fill_random(y, rng);
    test::set_keys(x, 7);
    test::set_keys(y, 7);
    e.to_fast(&x, a.p);
    e.to_fast(&y, b.p);
    InstanceHandle_t hx, hy;
    ASSERT_TRUE(type->getKey(a.p, &hx, false));
    ASSERT_TRUE(type->getKey(b.p, &hy, false));
    EXPECT_EQ(hx, hy) << "same key fields, different payload";
    test::set_keys(y, 8);
    e.to_fast(&y, b.p);
    ASSERT_TRUE(type->getKey(b.p, &hy, false));
    EXPECT_NE(hx, hy) << "different key fields";
  } else {
    EXPECT_FALSE(e.keyed);
  }
}

TEST(FastddsConvert, EveryTopicTypeRoundTripsBitExact) {
  std::mt19937_64 rng(20240611);
  std::apply([&](auto... t) { (check_type<decltype(t)>(rng), ...); }, msg::TopicTypes{});
}

TEST(FastddsConvert, RegistryHoldsExactlyTheTopicTypes) {
  std::size_t n = 0;
  const TypeEntry* const* all = transport::fastdds_gen::all_types(&n);
  std::set<std::string> registry;
  for (std::size_t i = 0; i < n; ++i) {
    registry.insert(all[i]->wire_name);
    EXPECT_EQ(std::string(all[i]->fastdds_class), std::string("tandem_fastdds::") + all[i]->wire_name);
  }
  std::set<std::string> topic_types;
  std::apply([&](auto... t) { (topic_types.insert(decltype(t)::kTypeName), ...); }, msg::TopicTypes{});
  EXPECT_EQ(registry, topic_types);
  EXPECT_EQ(transport::fastdds_gen::find_type("tandem::msg::NoSuchType"), nullptr);
  EXPECT_EQ(transport::fastdds_gen::find_type("tandem_fastdds::tandem::msg::VehicleState"), nullptr)
      << "only wire names are registered";
}

TEST(FastddsConvert, SpecialDoublesSurviveBitExact) {
  // -0.0, denormals, infinities and NaN payloads are values a physics state may legitimately
  // carry in a failure case; none may be normalised on the way.
  const uint64_t patterns[] = {0x8000000000000000ull, 0x0000000000000001ull, 0x7ff0000000000000ull,
                               0xfff0000000000000ull, 0x7ff8000000000001ull, 0x7ff4000000000000ull,
                               0xffffffffffffffffull};
  const TypeEntry& e = entry_of<msg::VehicleState>();
  std::unique_ptr<TopicDataType> type(e.make_type());
  for (uint64_t bits : patterns) {
    msg::VehicleState in{}, out{};
    double d;
    std::memcpy(&d, &bits, sizeof d);
    in.p_world_m = {d, d, d};
    in.psi_rad = d;
    round_trip(in, out, *type);
    EXPECT_TRUE(transport::bit_equal(in, out)) << std::hex << bits;
  }
}

TEST(FastddsConvert, BoundCheckNamesTheField) {
  const TypeEntry& shape = entry_of<msg::CableShape>();
  msg::CableShape s{};
  s.p_world_m.resize(513);
  const std::string err = shape.check_project(&s);
  EXPECT_NE(err.find("p_world_m"), std::string::npos) << err;
  EXPECT_NE(err.find("513"), std::string::npos) << err;
  EXPECT_NE(err.find("512"), std::string::npos) << err;

  const TypeEntry& tracks = entry_of<msg::ObstacleTrackSet>();
  msg::ObstacleTrackSet t{};
  t.tracks.resize(3);
  t.tracks[2].source = std::string(33, 'x');
  const std::string err2 = tracks.check_project(&t);
  EXPECT_NE(err2.find("tracks[2].source"), std::string::npos) << err2;
  EXPECT_NE(err2.find("string<32>"), std::string::npos) << err2;

  const TypeEntry& progress = entry_of<msg::Progress>();
  msg::Progress p{};
  p.state = static_cast<msg::ProgressState>(9);
  EXPECT_NE(progress.check_project(&p).find("state"), std::string::npos);
  p.state = msg::ProgressState::PROGRESS_DONE;
  p.reason = std::string("a\0b", 3);
  EXPECT_NE(progress.check_project(&p).find("NUL"), std::string::npos);
  p.reason = std::string(128, 'r');
  EXPECT_EQ(progress.check_project(&p), "") << "exactly at the bound is fine";
}

}  // namespace
