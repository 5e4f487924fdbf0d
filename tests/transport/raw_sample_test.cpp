// The raw-sample path (ErasedReader::take_raw) and the neutral XCDR1 codec, on every vendor
// and across vendor pairs: for every topic type, a random sample written through the typed
// path arrives through take_raw as exactly the bytes xcdr1::encode produces (body byte for
// byte; the encapsulation header and trailing padding as each vendor writes them), decodes
// back bit-equal, and carries a source timestamp (Fast DDS, Cyclone) near the writing time.
#include <gtest/gtest.h>

#include <algorithm>

#include <chrono>
#include <random>

#include "tandem/msg/messages.hpp"
#include "tandem/transport/random_sample.hpp"
#include "tandem/transport/topic_types.hpp"
#include "tandem/transport/vendor.hpp"
#include "tandem/transport/wall_clock.hpp"
#include "tandem/transport/xcdr1.hpp"
#include "transport_test_util.hpp"

namespace tandem::test {
namespace {

using transport::Vendor;
using namespace std::chrono_literals;

struct Pair {
  Vendor writer, reader;
};
std::string pair_name(const testing::TestParamInfo<Pair>& i) {
  return std::string(transport::to_string(i.param.writer)) + "_to_" + transport::to_string(i.param.reader);
}
std::vector<Pair> pairs() {
  std::vector<Pair> v;
  const auto vendors = transport::available_vendors();
  for (Vendor w : vendors)
    for (Vendor r : vendors)
      if ((w == Vendor::Local) == (r == Vendor::Local)) v.push_back({w, r});
  return v;
}

class RawSamples : public testing::TestWithParam<Pair> {};

TEST_P(RawSamples, EveryTopicTypeArrivesAsItsXcdr1Bytes) {
  auto pw = make_test_participant(GetParam().writer, "raw_writer");
  auto pr = GetParam().writer == Vendor::Local ? nullptr : make_test_participant(GetParam().reader, "raw_reader");
  transport::Participant& reader_side = pr ? *pr : *pw;
  const transport::QosProfile q = reliable_qos(16, transport::Durability::TransientLocal, "test::Raw");
  transport::for_each_topic_type([&](auto tag) {
    using T = typename decltype(tag)::type;
    SCOPED_TRACE(T::kTypeName);
    const std::string topic = unique_topic(std::string(T::kTypeName).substr(13));
    auto w = pw->create_writer<T>(topic, q);
    auto r = reader_side.create_reader<T>(topic, q);
    std::mt19937_64 rng(42);
    std::vector<T> sent(3);
    for (auto& s : sent) transport::fill_random(s, rng);
    ASSERT_TRUE(wait_until([&] { return w.status().matched_readers >= 1 && r.status().matched_writers >= 1; }, 10s));
    const int64_t before = transport::realtime_ns();
    for (const auto& s : sent) w.write(s);
    std::vector<std::vector<uint8_t>> got;
    std::vector<int64_t> source_ts;
    ASSERT_TRUE(wait_until(
        [&] {
          r.take_raw([&](const transport::RawSample& raw) {
            got.emplace_back(raw.data, raw.data + raw.size);
            source_ts.push_back(raw.source_timestamp_ns);
            EXPECT_GT(raw.reception_timestamp_ns, before - 1'000'000'000);
          });
          return got.size() >= sent.size();
        },
        10s));
    ASSERT_EQ(got.size(), sent.size());
    // Instances (keys) may arrive in any order; each received payload must be one sent sample.
    std::vector<bool> matched(sent.size(), false);
    for (std::size_t i = 0; i < got.size(); ++i) {
      const std::vector<uint8_t>& bytes = got[i];
      ASSERT_GE(bytes.size(), 4u);
      EXPECT_EQ(bytes[0], 0x00);
      EXPECT_EQ(bytes[1], 0x01) << "XCDR1 little-endian";
      T back;
      transport::xcdr1::decode(bytes.data(), bytes.size(), back);
      std::size_t j = 0;
      while (j < sent.size() && !(transport::bit_equal(back, sent[j]) && !matched[j])) ++j;
      ASSERT_LT(j, sent.size()) << "received a payload that decodes to no sent sample";
      matched[j] = true;
      const std::vector<uint8_t> expect = transport::xcdr1::encode(sent[j]);
      // Byte for byte, padding included: both vendors pad to a multiple of 4 with zeros. Cyclone
      // announces the count in the options byte as the encoder does; Fast DDS 2.9 leaves it 0.
      ASSERT_EQ(bytes.size(), expect.size());
      const auto diff = std::mismatch(expect.begin() + 4, expect.end(), bytes.begin() + 4);
      EXPECT_TRUE(diff.first == expect.end()) << "body differs at payload offset " << (diff.first - expect.begin());
      EXPECT_EQ(bytes[2], 0);
      if (GetParam().writer == transport::Vendor::FastDds) EXPECT_EQ(bytes[3], 0) << "Fast DDS options";
      else EXPECT_EQ(bytes[3], expect[3]) << "options (padding count)";
      if (GetParam().writer != Vendor::Local) {
        EXPECT_GE(source_ts[i], before - 1'000'000'000) << "source timestamp";
        EXPECT_LE(source_ts[i], transport::realtime_ns() + 1'000'000'000);
      }
    }
  });
}

INSTANTIATE_TEST_SUITE_P(Vendors, RawSamples, testing::ValuesIn(pairs()), pair_name);

// The decoder names the field and refuses what does not fit the IDL.
TEST(Xcdr1, DecoderErrorsNameTheField) {
  msg::Progress p;
  p.reason = "boom";
  p.step_digests = {1, 2, 3};
  std::vector<uint8_t> b = transport::xcdr1::encode(p);
  msg::Progress back;
  transport::xcdr1::decode(b.data(), b.size(), back);
  EXPECT_EQ(back, p);
  const std::string boom = "boom";
  const auto in_boom = std::search(b.begin(), b.end(), boom.begin(), boom.end());
  ASSERT_NE(in_boom, b.end());
  std::vector<uint8_t> cut(b.begin(), in_boom + 2);  // into the string "boom"
  try {
    transport::xcdr1::decode(cut.data(), cut.size(), back);
    FAIL();
  } catch (const transport::xcdr1::DecodeError& e) {
    EXPECT_NE(std::string(e.what()).find("reason"), std::string::npos) << e.what();
  }
  std::vector<uint8_t> bad_enum = b;
  // state follows component_id (4), header (4 pad + 24 + ... ) : find it by encoding a known value
  msg::Progress q = p;
  q.state = msg::ProgressState::PROGRESS_ABORT;
  const std::vector<uint8_t> b2 = transport::xcdr1::encode(q);
  std::size_t at = 0;
  for (std::size_t i = 4; i < b.size(); ++i)
    if (b[i] != b2[i]) { at = i; break; }
  ASSERT_GT(at, 0u);
  bad_enum[at] = 9;
  EXPECT_THROW(transport::xcdr1::decode(bad_enum.data(), bad_enum.size(), back), transport::xcdr1::DecodeError);
  std::vector<uint8_t> be = b;
  be[1] = 0x00;
  EXPECT_THROW(transport::xcdr1::decode(be.data(), be.size(), back), transport::xcdr1::DecodeError);
}

// The spec's worked example (recording.md 4.3) has a string and a sequence<float>; our
// types have neither float sequences nor bare strings at top level, so check the layout rules
// on a type that has a string and a double after an odd offset: FrameHeader after a uint32.
TEST(Xcdr1, AlignmentIsMeasuredFromTheBody) {
  msg::HookState h;
  h.vehicle_id = 1;
  h.header.producer_id = 2;
  h.header.step = 3;
  const auto b = transport::xcdr1::encode(h);
  // 4 header + vehicle_id(4) + producer_id(4) + step aligned to 8 from body start: body offset 8.
  ASSERT_GE(b.size(), 20u);
  EXPECT_EQ(b[4], 1);
  EXPECT_EQ(b[8], 2);
  EXPECT_EQ(b[12], 3);  // body offset 8 is 8-aligned: no padding
  EXPECT_EQ(b.size(), 4u + 4 + 4 + 8 + 8 + 8 + 6 * 8);
}

}  // namespace
}  // namespace tandem::test
