// libFuzzer target: the XCDR1 codec (transport::xcdr1) for every topic type, as replay and the
// raw-sample path decode recorded and received payloads. The first input byte picks the type
// (its index in msg::TopicTypes) and the mode:
//   decode (even): the rest is a payload; decoding it either throws DecodeError naming the type
//     or gives a sample that encodes and decodes back to itself, bit for bit, in no more bytes
//     than the input had;
//   round trip (odd): the rest seeds a random sample of the type within its IDL bounds (as the
//     wire tests make them), which must encode and decode back to itself bit for bit.
#include <cstring>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "fuzz_support.hpp"
#include "tandem/transport/random_sample.hpp"
#include "tandem/transport/topic_types.hpp"
#include "tandem/transport/xcdr1.hpp"

using namespace tandem;
namespace xcdr1 = transport::xcdr1;

namespace {

template <class T>
void check_round_trip(const T& sample, const char* how) {
  const std::vector<uint8_t> bytes = xcdr1::encode(sample);
  if (bytes.size() % 4 != 0) fuzz::fuzz_fail(std::string(T::kTypeName) + ": encoding not padded to 4");
  T back{};
  try {
    xcdr1::decode(bytes.data(), bytes.size(), back);
  } catch (const xcdr1::DecodeError& e) {
    fuzz::fuzz_fail(std::string(how) + ": our own encoding does not decode: " + e.what());
  }
  if (!transport::bit_equal(sample, back)) fuzz::fuzz_fail(std::string(how) + ": " + T::kTypeName + " changes in a round trip");
}

template <class T>
void decode_bytes(const uint8_t* data, std::size_t size) {
  T sample{};
  try {
    xcdr1::decode(data, size, sample);
  } catch (const xcdr1::DecodeError& e) {
    fuzz::expect_names(e, T::kTypeName);
    return;
  }
  if (xcdr1::encode(sample).size() > size + 3) fuzz::fuzz_fail(std::string(T::kTypeName) + ": a decoded sample encodes larger");
  check_round_trip(sample, "decoded sample");
}

template <class T>
void random_round_trip(const uint8_t* data, std::size_t size) {
  std::seed_seq seq(data, data + size);
  std::mt19937_64 rng(seq);
  T sample{};
  transport::fill_random(sample, rng);
  check_round_trip(sample, "random sample");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  constexpr std::size_t kTypes = std::tuple_size_v<msg::TopicTypes>;
  const std::size_t index = (data[0] >> 1) % kTypes;
  const bool round_trip = (data[0] & 1u) != 0;
  std::size_t i = 0;
  transport::for_each_topic_type([&](auto tag) {
    using T = typename decltype(tag)::type;
    if (i++ != index) return;
    if (round_trip)
      random_round_trip<T>(data + 1, size - 1);
    else
      decode_bytes<T>(data + 1, size - 1);
  });
  return 0;
}
