// The generated Cyclone converters (idl/codegen/gen_cyclone.py): project struct -> idlc C struct
// -> project struct, bit-exact, for random samples of every topic type, at the IDL bounds, and
// the errors for values the IDL cannot carry. Run once by hand under valgrind for leaks (see the
// backend's report).
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "cyclonedds_test_util.hpp"
#include "cyclonedds_types.hpp"
#include "tandem/transport/random_sample.hpp"

namespace tandem {
namespace {

using transport::TransportError;
using transport::cyclonedds::CSample;
using transport::cyclonedds::CycloneType;
using transport::cyclonedds::find_cyclone_type;

template <class T>
const CycloneType& type_of() {
  const CycloneType* t = find_cyclone_type(T::kTypeName);
  if (!t) throw std::runtime_error(std::string("no Cyclone type for ") + T::kTypeName);
  return *t;
}

template <class T>
T round_trip(const T& in) {
  const CycloneType& type = type_of<T>();
  CSample c(type);
  c.assign(&in);
  T out{};
  // Pre-fill the output with junk: from_c must overwrite every field.
  std::mt19937_64 junk(99);
  transport::fill_random(out, junk);
  type.from_c(c.get(), &out);
  return out;
}

TEST(CycloneConvert, RegistryHasEveryTopicTypeUnderItsWireName) {
  cyctest::for_each_topic_type([](auto tag) {
    using T = typename decltype(tag)::type;
    const CycloneType* t = find_cyclone_type(T::kTypeName);
    ASSERT_NE(t, nullptr) << T::kTypeName;
    EXPECT_STREQ(t->descriptor->m_typename, T::kTypeName);
    EXPECT_EQ(t->descriptor->m_size, t->c_size) << T::kTypeName;
  });
  EXPECT_EQ(find_cyclone_type("tandem::msg::NoSuchType"), nullptr);
}

TEST(CycloneConvert, RandomSamplesRoundTripBitExact) {
  constexpr int kSamples = 300;
  cyctest::for_each_topic_type([](auto tag) {
    using T = typename decltype(tag)::type;
    std::mt19937_64 rng(std::hash<std::string>{}(T::kTypeName));
    for (int i = 0; i < kSamples; ++i) {
      T in{};
      // Every other sample with longer sequences and strings (still within the bounds).
      transport::fill_random(in, rng, i % 2 ? transport::FillLimits{64, 200} : transport::FillLimits{});
      const T out = round_trip(in);
      ASSERT_TRUE(transport::bit_equal(in, out)) << T::kTypeName << " sample " << i;
    }
  });
}

TEST(CycloneConvert, SamplesAtTheirBoundsRoundTripBitExact) {
  cyctest::for_each_topic_type([](auto tag) {
    using T = typename decltype(tag)::type;
    std::mt19937_64 rng(7);
    for (int i = 0; i < 3; ++i) {
      T in{};
      cyctest::fill_at_bound(in, rng, /*unbounded_len=*/100'000);
      const T out = round_trip(in);
      ASSERT_TRUE(transport::bit_equal(in, out)) << T::kTypeName;
    }
  });
  // The largest: 2048 obstacle tracks, each with a 32-character source name.
  msg::ObstacleTrackSet set{};
  std::mt19937_64 rng(3);
  cyctest::fill_at_bound(set, rng, 10);
  ASSERT_EQ(set.tracks.size(), 2048u);
  ASSERT_EQ(set.tracks.back().source.size(), 32u);
  EXPECT_TRUE(transport::bit_equal(set, round_trip(set)));
}

TEST(CycloneConvert, EmptySequencesAndStringsRoundTrip) {
  cyctest::for_each_topic_type([](auto tag) {
    using T = typename decltype(tag)::type;
    const T in{};
    EXPECT_TRUE(transport::bit_equal(in, round_trip(in))) << T::kTypeName;
  });
}

TEST(CycloneConvert, StringOverItsBoundIsAnErrorNamingTheField) {
  const CycloneType& type = type_of<msg::Progress>();
  CSample c(type);
  msg::Progress p{};
  p.reason = std::string(128, 'x');
  EXPECT_NO_THROW(c.assign(&p));
  p.reason.push_back('y');
  try {
    c.assign(&p);
    FAIL() << "a 129-byte string<128> was accepted";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("Progress.reason"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("129"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("128"), std::string::npos) << e.what();
  }
}

TEST(CycloneConvert, NestedOverBoundStringNamesThePath) {
  const CycloneType& type = type_of<msg::RunConfig>();
  CSample c(type);
  msg::RunConfig rc{};
  rc.roster.resize(5);
  rc.config_json = std::string(5000, '{');  // unbounded: fine
  rc.roster[3].name = std::string(65, 'n');  // string<64>
  try {
    c.assign(&rc);
    FAIL() << "over-bound roster name accepted";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("RunConfig.roster[3].name"), std::string::npos) << e.what();
  }
  // The CSample is clean after the failure and usable again.
  rc.roster[3].name = "heli1";
  ASSERT_NO_THROW(c.assign(&rc));
  msg::RunConfig out{};
  type.from_c(c.get(), &out);
  EXPECT_TRUE(transport::bit_equal(rc, out));
}

TEST(CycloneConvert, SequenceOverItsBoundIsAnError) {
  const CycloneType& type = type_of<msg::ObstacleTrackSet>();
  CSample c(type);
  msg::ObstacleTrackSet s{};
  s.tracks.resize(2049);
  try {
    c.assign(&s);
    FAIL() << "2049 tracks accepted for sequence<ObstacleTrack, 2048>";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("ObstacleTrackSet.tracks"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("2049"), std::string::npos) << e.what();
  }
  msg::CableShape shape{};
  shape.p_world_m.resize(513);
  CSample c2(type_of<msg::CableShape>());
  EXPECT_THROW(c2.assign(&shape), TransportError);
  msg::WindField wind{};
  wind.shelters.resize(65);
  CSample c3(type_of<msg::WindField>());
  EXPECT_THROW(c3.assign(&wind), TransportError);
}

TEST(CycloneConvert, FailureHalfWayThroughASequenceReleasesWhatWasAllocated) {
  // Track 1500 of 2048 is bad: the 1500 converted tracks are released (valgrind: no leak).
  const CycloneType& type = type_of<msg::ObstacleTrackSet>();
  CSample c(type);
  msg::ObstacleTrackSet s{};
  s.tracks.resize(2048);
  s.tracks[1500].source = std::string(33, 's');
  try {
    c.assign(&s);
    FAIL();
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("ObstacleTrackSet.tracks[1500].source"), std::string::npos) << e.what();
  }
}

TEST(CycloneConvert, EmbeddedNulWouldTruncateAndIsAnError) {
  CSample c(type_of<msg::RunConfig>());
  msg::RunConfig rc{};
  rc.config_json = std::string("{\"a\":1}\0{\"b\":2}", 15);
  try {
    c.assign(&rc);
    FAIL() << "a string with an embedded NUL was accepted";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("RunConfig.config_json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("NUL"), std::string::npos) << e.what();
  }
}

TEST(CycloneConvert, EnumOutOfRangeIsAnError) {
  CSample c(type_of<msg::Progress>());
  msg::Progress p{};
  p.state = static_cast<msg::ProgressState>(4);
  try {
    c.assign(&p);
    FAIL() << "enum value 4 of a 4-value enum accepted";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("Progress.state"), std::string::npos) << e.what();
  }
  p.state = msg::ProgressState::PROGRESS_ABORT;
  EXPECT_NO_THROW(c.assign(&p));
}

}  // namespace
}  // namespace tandem
