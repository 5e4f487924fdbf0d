// Writes the generated seed corpora of the fuzz targets into OUT/<target>/ (tests/fuzz/run.sh
// calls it; the targets that read the project's own files get those copied by run.sh instead):
//   mcap/     recordings as the recorder writes them (every compression, small chunks so that
//             there are several, messages of every topic type), and a truncated one;
//   xcdr1/    per topic type, a payload of a random sample (decode mode) and a seed (round trip);
//   track_file/, track_fusion/, pki/: rows and files like the ones the tests use.
// Deterministic (fixed seeds), so a corpus is the same on every machine.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "tandem/obstacles/track_file.hpp"
#include "tandem/recorder/recording.hpp"
#include "tandem/security/pki.hpp"
#include "tandem/transport/random_sample.hpp"
#include "tandem/transport/topic_types.hpp"
#include "tandem/transport/xcdr1.hpp"

using namespace tandem;
namespace fs = std::filesystem;

namespace {

void put(const fs::path& p, const std::string& bytes) {
  fs::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << bytes;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void mcap_seeds(const fs::path& out) {
  const recorder::Compression kinds[] = {recorder::Compression::None, recorder::Compression::Lz4,
                                         recorder::Compression::Zstd};
  const char* const names[] = {"none", "lz4", "zstd"};
  fs::create_directories(out);
  int file = 0;
  for (const auto c : kinds) {
    const fs::path path = out / ("rec-" + std::string(names[file]) + ".mcap");
    fs::remove(path);
    fs::remove(path.string() + ".active");
    recorder::WriterOptions opt;
    opt.compression = c;
    opt.chunk_target_bytes = 600;  // several chunks in a small file
    recorder::Recording rec(path.string(), opt, {{"run_id", "fuzz-seed"}, {"mode", "lockstep"}});
    std::mt19937_64 rng(42 + file++);
    std::vector<std::size_t> topics;
    std::vector<std::vector<std::vector<uint8_t>>> payloads;
    transport::for_each_topic_type([&](auto tag) {
      using T = typename decltype(tag)::type;
      topics.push_back(rec.add_topic(std::string("tandem/") + T::kTypeName, T::kTypeName, {{"qos", "lockstep::Frame"}}));
      std::vector<std::vector<uint8_t>> p;
      for (int i = 0; i < 2; ++i) {
        T sample{};
        transport::fill_random(sample, rng, {2, 6});
        p.push_back(transport::xcdr1::encode(sample));
      }
      payloads.push_back(p);
    });
    uint64_t t = 1'000'000;
    for (int round = 0; round < 2; ++round)
      for (std::size_t i = 0; i < topics.size(); ++i) {
        const auto& b = payloads[i][static_cast<std::size_t>(round)];
        rec.record(topics[i], std::to_string(round + 1), b.data(), b.size(), t, t, static_cast<int64_t>(t));
        t += 1'000'000;
      }
    rec.metadata("run_config", {{"scenario", "figure-eight"}});
    rec.close({{"dropped", "0"}});
    if (c == recorder::Compression::Zstd) {  // what a killed recorder leaves: the file without its end
      const std::string bytes = read_text(path);
      put(out / "killed.mcap.active", bytes.substr(0, bytes.size() * 2 / 3));
    }
  }
}

void xcdr1_seeds(const fs::path& out) {
  std::size_t index = 0;
  std::mt19937_64 rng(7);
  transport::for_each_topic_type([&](auto tag) {
    using T = typename decltype(tag)::type;
    for (int i = 0; i < 2; ++i) {
      T sample{};
      transport::fill_random(sample, rng, {3, 8});
      const std::vector<uint8_t> b = transport::xcdr1::encode(sample);
      std::string bytes(1, static_cast<char>(2 * index));
      bytes.append(b.begin(), b.end());
      put(out / (std::string(T::kTypeName).substr(12) + "-" + std::to_string(i) + ".bin"), bytes);
    }
    put(out / (std::string(T::kTypeName).substr(12) + "-random.bin"), std::string(1, static_cast<char>(2 * index + 1)) + "seed");
    ++index;
  });
}

void track_seeds(const fs::path& out) {
  const auto rows = obstacles::constant_velocity_rows(7, 1, {10, -5, 20}, {1.5, 0, -0.25}, {0.5, 0.5, 0.5}, 5, 2, 1);
  std::ostringstream csv, csv_long, jsonl;
  csv << "t_s,source_id,track_id,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,ex_m,ey_m,ez_m\n# a comment\n\n";
  csv_long << "t_s,source_id,track_id,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,ex_m,ey_m,ez_m,stamp_s,valid_s\n";
  for (const auto& r : rows) {
    const double t = r.t_ns * 1e-9;
    csv << t << ",7,1," << r.p_world_m.x() << "," << r.p_world_m.y() << "," << r.p_world_m.z() << ",1.5,0,-0.25,0.5,0.5,0.5\n";
    csv_long << t << ",7,2,nan," << r.p_world_m.y() << ",inf,1.5,0,-0.25,0.5,0.5,0.5," << t - 0.1 << ",0.5\n";
    jsonl << "{\"t_s\": " << t << ", \"source_id\": 7, \"track_id\": 3, \"p_world_m\": [" << r.p_world_m.x() << ", "
          << r.p_world_m.y() << ", " << r.p_world_m.z() << "], \"v_world_m_s\": [1.5, 0, -0.25], \"extent_m\": [0.5, 0.5, 0.5], "
          << "\"stamp_s\": " << t << ", \"valid_s\": 1.0}\n";
  }
  put(out / "track_file" / "rows.csv", csv.str());
  put(out / "track_file" / "rows-stamped.csv", csv_long.str());
  put(out / "track_file" / "rows.jsonl", jsonl.str());
  put(out / "track_file" / "mixed.txt", csv.str() + jsonl.str());
  std::mt19937_64 rng(11);
  for (int i = 0; i < 8; ++i) {
    std::string bytes(64 + 32 * i, '\0');
    for (char& c : bytes) c = static_cast<char>(rng());
    put(out / "track_fusion" / ("random-" + std::to_string(i) + ".bin"), bytes);
  }
}

void pki_seeds(const fs::path& out) {
  const fs::path dir = out / "pki-made";
  security::PkiSpec spec;
  spec.governance = {{"encrypt", "ENCRYPT", "ENCRYPT", "ENCRYPT", "ENCRYPT"}};
  spec.identities = {{"fuzz", "fuzz", security::HandshakeHalf::Any, {"tandem/velocity_command"}, {"*"}, {}}};
  security::create_pki(dir.string(), spec);
  const char* const files[] = {"ca.cert.pem", "fuzz.cert.pem", "fuzz.key.pem", "governance-encrypt.p7s",
                               "fuzz.permissions.p7s", "fuzz.permissions.xml"};
  for (int i = 0; i < 6; ++i) put(out / "pki" / (std::to_string(i) + "-" + files[i]), std::string(1, static_cast<char>(i)) + read_text(dir / files[i]));
  fs::remove_all(dir);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: fuzz_seeds OUT_DIR\n";
    return 2;
  }
  const fs::path out = argv[1];
  try {
    mcap_seeds(out / "mcap");
    xcdr1_seeds(out / "xcdr1");
    track_seeds(out);
    pki_seeds(out);
  } catch (const std::exception& e) {
    std::cerr << "fuzz_seeds: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
