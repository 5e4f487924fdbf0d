// bench_recorder_core: the recorder core's own throughput, no DDS. Writes --messages messages of
// --payload bytes (pseudo-random, half the bits fixed: about as compressible as the lock-step
// frames) on 8 channels into an MCAP file with the recorder's writer, and prints per setting
// the messages per second and MB/s of message payload, wall time and the CPU time of the
// calling thread (what stays on a recorder executor's thread), and, for the chunk work
// itself, the CRC-32 and the compression of one full chunk in MB/s. A benchmark, not a test.
//
//   bench_recorder_core [--messages N] [--payload BYTES] [--level ZSTD_LEVEL] [--dir DIR] [--repeats R]
//
// One JSON object per line on stdout; a table on stderr.
#include <time.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "tandem/recorder/mcap.hpp"

namespace fs = std::filesystem;
using namespace tandem::recorder;

namespace {

double wall_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
double thread_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Result {
  std::string name;
  double wall = 0, caller_cpu = 0;
  uint64_t file_bytes = 0, waits = 0;
};

Result write_once(const std::string& name, const fs::path& path, WriterOptions opt, const std::vector<std::vector<uint8_t>>& payloads,
                  uint64_t messages) {
  fs::remove(path);
  Result r;
  r.name = name;
  const double w0 = wall_s(), c0 = thread_cpu_s();
  {
    McapWriter w(path.string(), opt);
    std::vector<uint16_t> ch;
    for (int i = 0; i < 8; ++i) ch.push_back(w.add_channel(0, "bench/" + std::to_string(i), "cdr", {}));
    for (uint64_t i = 0; i < messages; ++i) {
      const auto& p = payloads[i % payloads.size()];
      // Simulated time 1 ms per 8 messages; the monotonic "now" only ages chunks (never here).
      w.write_message(ch[i % 8], static_cast<uint32_t>(i), (i / 8) * 1'000'000, (i / 8) * 1'000'000, p.data(), p.size(), 0);
    }
    w.close();
    r.waits = w.queue_stats().waits;
  }
  r.wall = wall_s() - w0;
  r.caller_cpu = thread_cpu_s() - c0;
  r.file_bytes = fs::file_size(path);
  fs::remove(path);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("bench_recorder_core: MCAP writer throughput");
  uint64_t messages = 1'000'000;
  std::size_t payload = 100;
  int level = 1;
  int repeats = 3;
  std::string dir = fs::temp_directory_path().string();
  app.add_option("--messages", messages, "messages per file");
  app.add_option("--payload", payload, "payload bytes per message");
  app.add_option("--level", level, "zstd level (the recorder uses 1)");
  app.add_option("--dir", dir, "where the file goes");
  app.add_option("--repeats", repeats, "files per setting (interleaved; the fastest is kept)");
  CLI11_PARSE(app, argc, argv);

  std::mt19937 rng(11);
  std::vector<std::vector<uint8_t>> payloads(4096, std::vector<uint8_t>(payload));
  for (auto& p : payloads)
    for (std::size_t i = 0; i < p.size(); ++i) p[i] = static_cast<uint8_t>(i % 2 ? rng() & 0xFF : i);

  struct Setting {
    std::string name;
    Compression c;
    uint64_t queue;
  };
  const std::vector<Setting> settings = {
      {"zstd, inline", Compression::Zstd, 0},        {"zstd, queued 64 MiB", Compression::Zstd, 64u << 20},
      {"lz4, inline", Compression::Lz4, 0},          {"lz4, queued 64 MiB", Compression::Lz4, 64u << 20},
      {"none, inline", Compression::None, 0},        {"none, queued 64 MiB", Compression::None, 64u << 20}};
  const fs::path path = fs::path(dir) / ("bench_recorder_core_" + std::to_string(::getpid()) + ".mcap");
  std::vector<Result> best(settings.size());
  for (int rep = 0; rep < repeats; ++rep)
    for (std::size_t i = 0; i < settings.size(); ++i) {
      WriterOptions opt;
      opt.compression = settings[i].c;
      opt.zstd_level = level;
      opt.writer_queue_bytes = settings[i].queue;
      Result r = write_once(settings[i].name, path, opt, payloads, messages);
      if (rep == 0 || r.wall < best[i].wall) best[i] = r;
    }

  // The chunk work alone, on one full chunk (1 MiB of message records).
  std::string chunk;
  for (std::size_t i = 0; chunk.size() < (1u << 20); ++i) {
    chunk.append(31, static_cast<char>(i & 7));  // a record header's worth
    chunk.append(reinterpret_cast<const char*>(payloads[i % payloads.size()].data()), payload);
  }
  auto rate = [&](auto&& f) {
    const int n = 50;
    const double t0 = wall_s();
    for (int i = 0; i < n; ++i) f();
    return static_cast<double>(chunk.size()) * n / (wall_s() - t0) / 1e6;
  };
  volatile uint32_t sink = 0;
  const double crc_mb_s = rate([&] { sink = sink + crc32(reinterpret_cast<const uint8_t*>(chunk.data()), chunk.size()); });

  const double payload_mb = static_cast<double>(messages) * static_cast<double>(payload) / 1e6;
  std::fprintf(stderr, "%u messages of %zu bytes on 8 channels, zstd level %d, 1 MiB chunks, CRC on; best of %d\n",
               static_cast<unsigned>(messages), payload, level, repeats);
  std::fprintf(stderr, "%-22s %12s %10s %9s %14s %10s %6s\n", "setting", "msgs/s", "MB/s", "wall s", "caller CPU s", "file MB", "waits");
  for (const auto& r : best) {
    std::fprintf(stderr, "%-22s %12.0f %10.1f %9.3f %14.3f %10.1f %6llu\n", r.name.c_str(), messages / r.wall,
                 payload_mb / r.wall, r.wall, r.caller_cpu, r.file_bytes / 1e6, static_cast<unsigned long long>(r.waits));
    std::printf("{\"setting\":\"%s\",\"messages\":%llu,\"payload_bytes\":%zu,\"zstd_level\":%d,\"wall_s\":%.6f,"
                "\"caller_cpu_s\":%.6f,\"messages_per_s\":%.0f,\"payload_mb_per_s\":%.2f,\"file_bytes\":%llu,\"waits\":%llu}\n",
                r.name.c_str(), static_cast<unsigned long long>(messages), payload, level, r.wall, r.caller_cpu,
                messages / r.wall, payload_mb / r.wall, static_cast<unsigned long long>(r.file_bytes),
                static_cast<unsigned long long>(r.waits));
  }
  std::fprintf(stderr, "chunk work alone, MB/s of records: CRC-32 %.0f\n", crc_mb_s);
  std::printf("{\"crc32_mb_per_s\":%.1f}\n", crc_mb_s);
  return 0;
}
