// Writes golden MCAP files for the npm readers (tests/mcap/golden.mjs): one channel per topic
// type of tandem_msgs.idl with the generated omgidl schema text, random samples encoded by the
// neutral XCDR1 encoder, for each compression; and beside each file the expected values as
// JSON (64-bit integers and doubles as exact decimal strings), so the official decoder's
// output can be compared field for field (recording.md 7.3, checks 1 and 2).
//
//   golden_writer OUT_DIR
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>

#include "tandem/transport/random_sample.hpp"
#include "tandem/recorder/mcap.hpp"
#include "tandem/recorder/schemas.hpp"
#include "tandem/transport/topic_types.hpp"
#include "tandem/transport/xcdr1.hpp"

using namespace tandem;

namespace {

template <class F>
nlohmann::json to_json(const F& f) {
  using T = std::decay_t<F>;
  if constexpr (std::is_same_v<T, bool>) {
    return f;
  } else if constexpr (std::is_enum_v<T>) {
    return static_cast<int32_t>(f);
  } else if constexpr (std::is_floating_point_v<T>) {
    char b[64];
    std::snprintf(b, sizeof b, "%.17g", static_cast<double>(f));
    return std::string(b);
  } else if constexpr (std::is_integral_v<T> && sizeof(T) == 8) {
    return std::to_string(f);
  } else if constexpr (std::is_integral_v<T>) {
    return static_cast<int64_t>(f);
  } else if constexpr (std::is_same_v<T, std::string>) {
    return f;
  } else if constexpr (requires { T::kTypeName; }) {
    nlohmann::json o = nlohmann::json::object();
    T::visit(f, [&](const auto& info, const auto& field) { o[info.name] = to_json(field); });
    return o;
  } else {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& e : f) a.push_back(to_json(e));
    return a;
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: golden_writer OUT_DIR\n";
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  for (const auto& [cname, c] : {std::pair{"none", recorder::Compression::None}, std::pair{"lz4", recorder::Compression::Lz4},
                                 std::pair{"zstd", recorder::Compression::Zstd}}) {
    const auto path = dir / (std::string("golden-") + cname + ".mcap");
    std::filesystem::remove(path);
    recorder::WriterOptions opt;
    opt.compression = c;
    opt.chunk_target_bytes = 8192;
    recorder::McapWriter w(path.string(), opt);
    nlohmann::json expected = nlohmann::json::array();
    std::mt19937_64 rng(2024);
    uint64_t t = 1;
    transport::for_each_topic_type([&](auto tag) {
      using T = typename decltype(tag)::type;
      const uint16_t s = w.add_schema(T::kTypeName, "omgidl", std::string(recorder::schema_text(T::kTypeName)));
      const uint16_t ch = w.add_channel(s, std::string("golden/") + T::kTypeName, "cdr", {});
      for (int i = 0; i < 5; ++i) {
        T sample;
        transport::fill_random(sample, rng);
        const auto bytes = transport::xcdr1::encode(sample);
        w.write_message(ch, static_cast<uint32_t>(i + 1), t, t, bytes.data(), bytes.size(), 0);
        expected.push_back({{"topic", std::string("golden/") + T::kTypeName}, {"log_time", std::to_string(t)}, {"value", to_json(sample)}});
        ++t;
      }
    });
    w.close();
    std::ofstream(dir / (std::string("golden-") + cname + ".json")) << expected.dump() << "\n";
    std::cout << path.string() << ": " << w.statistics().message_count << " messages\n";
  }
  return 0;
}
