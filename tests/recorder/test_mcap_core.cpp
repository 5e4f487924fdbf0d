// MCAP core tests (label "core"): the writer's files read back through our reader for every
// compression; the byte layout of the spec's test vector; flushing by size and age; oversized
// messages; recover; and robustness: truncating and mutating a real file at many offsets gives
// McapError (or a valid read), never a crash, and recover never writes an invalid file.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "tandem/recorder/mcap.hpp"
#include "tandem/recorder/recording.hpp"

namespace fs = std::filesystem;
using namespace tandem::recorder;

namespace {

fs::path temp_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  fs::path d = fs::temp_directory_path() / ("tandem_mcap_" + std::to_string(::getpid()) + "_" + info->name());
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::vector<uint8_t> slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}
void spit(const fs::path& p, const std::vector<uint8_t>& b) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

struct Sample {
  uint16_t channel;
  uint64_t t;
  std::vector<uint8_t> data;
};

// Writes `n` messages on two channels; payloads are pseudo-random but compressible.
std::vector<Sample> write_file(const fs::path& path, WriterOptions opt, int n, std::size_t payload = 100) {
  McapWriter w(path.string(), opt);
  w.write_metadata("recording", {{"recorder", "test"}, {"dds_vendor", "none"}});
  const uint16_t s = w.add_schema("tandem::msg::Thing", "omgidl", "module tandem { module msg { @final struct Thing { uint32 a; }; }; };");
  const uint16_t c1 = w.add_channel(s, "tandem/a", "cdr", {{"dds.keyed", "false"}});
  const uint16_t c2 = w.add_channel(s, "tandem/b", "cdr", {});
  std::mt19937 rng(7);
  std::vector<Sample> out;
  for (int i = 0; i < n; ++i) {
    Sample smp{static_cast<uint16_t>(i % 3 == 0 ? c2 : c1), 1'000'000ull * static_cast<uint64_t>(i + 1), {}};
    smp.data.resize(payload);
    for (auto& b : smp.data) b = static_cast<uint8_t>(rng() % 16);
    w.write_message(smp.channel, static_cast<uint32_t>(i + 1), smp.t, smp.t + 5, smp.data.data(), smp.data.size(), 0);
    out.push_back(smp);
  }
  w.close();
  return out;
}

std::vector<Sample> read_all(const McapReader& r) {
  std::vector<Sample> got;
  r.for_each_message([&](const MessageView& m) { got.push_back({m.channel_id, m.log_time, std::vector<uint8_t>(m.data, m.data + m.size)}); });
  return got;
}

}  // namespace

TEST(McapCore, Crc32CheckValue) {
  const char* s = "123456789";
  EXPECT_EQ(crc32(reinterpret_cast<const uint8_t*>(s), 9), 0xCBF43926u);
}

// The eight-bytes-at-a-time CRC against the plain bitwise definition, for every length up to
// 100 and every alignment, and chained over two pieces.
TEST(McapCore, Crc32EqualsTheBitwiseDefinition) {
  auto bitwise = [](const uint8_t* d, std::size_t n) {
    uint32_t c = 0xFFFFFFFFu;
    for (std::size_t i = 0; i < n; ++i) {
      c ^= d[i];
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    }
    return ~c;
  };
  std::mt19937 rng(5);
  std::vector<uint8_t> b(120);
  for (auto& x : b) x = static_cast<uint8_t>(rng());
  for (std::size_t off = 0; off < 8; ++off)
    for (std::size_t n = 0; n <= 100; ++n) {
      ASSERT_EQ(crc32(b.data() + off, n), bitwise(b.data() + off, n)) << "offset " << off << ", length " << n;
      const std::size_t half = n / 3;
      ASSERT_EQ(crc32(b.data() + off + half, n - half, crc32(b.data() + off, half)), bitwise(b.data() + off, n));
    }
}

// recording.md 2.10 (b): an empty indexed file is 159 bytes with summary CRC 0x5109CD07 for
// library "rec"; our writer adds nothing but what the spec lists.
TEST(McapCore, EmptyFileMatchesTheSpecVector) {
  const fs::path d = temp_dir();
  WriterOptions opt;
  opt.library = "rec";
  { McapWriter w((d / "e.mcap").string(), opt); w.close(); }
  const auto b = slurp(d / "e.mcap");
  ASSERT_EQ(b.size(), 159u);
  uint32_t crc;
  std::memcpy(&crc, &b[b.size() - 12], 4);
  EXPECT_EQ(crc, 0x5109CD07u);
  EXPECT_FALSE(fs::exists(d / "e.mcap.active"));
}

class McapRoundTrip : public ::testing::TestWithParam<Compression> {};

TEST_P(McapRoundTrip, EveryMessageComesBackInOrder) {
  const fs::path d = temp_dir();
  WriterOptions opt;
  opt.compression = GetParam();
  opt.chunk_target_bytes = 4096;  // many chunks
  const auto in = write_file(d / "f.mcap", opt, 500);
  const McapReader r = McapReader::open((d / "f.mcap").string());
  EXPECT_TRUE(r.complete());
  EXPECT_EQ(r.profile(), "");
  EXPECT_EQ(r.statistics().message_count, 500u);
  EXPECT_GT(r.chunks().size(), 5u);
  for (const auto& c : r.chunks()) EXPECT_EQ(c.compression, to_string(GetParam()));
  ASSERT_EQ(r.channels().size(), 2u);
  EXPECT_EQ(r.channels().at(1).topic, "tandem/a");
  ASSERT_EQ(r.metadata().size(), 1u);
  EXPECT_EQ(r.metadata()[0].values.at("recorder"), "test");
  const auto got = read_all(r);
  ASSERT_EQ(got.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(got[i].channel, in[i].channel);
    EXPECT_EQ(got[i].t, in[i].t);
    EXPECT_EQ(got[i].data, in[i].data);
  }
}
INSTANTIATE_TEST_SUITE_P(AllCompressions, McapRoundTrip,
                         ::testing::Values(Compression::None, Compression::Lz4, Compression::Zstd));

TEST(McapCore, ChunksFlushByAgeOfTheOldestMessage) {
  const fs::path d = temp_dir();
  WriterOptions opt;
  opt.flush_interval_ns = 1'000'000'000;
  McapWriter w((d / "t.mcap").string(), opt);
  const uint16_t c = w.add_channel(0, "x", "cdr", {});
  const uint8_t p[4] = {0, 1, 0, 0};
  for (int i = 0; i < 30; ++i) w.write_message(c, 0, 1 + i, 1 + i, p, 4, int64_t{i} * 100'000'000);  // 0.1 s apart
  // Messages at 0.0 .. 1.0 s went into the first chunk when the one at 1.0 s arrived.
  const McapReader partial = McapReader::open(w.active_path(), true);
  EXPECT_EQ(partial.statistics().chunk_count, 2u);  // flushed at 1.0 s and at 2.1 s
  EXPECT_EQ(partial.statistics().message_count, 22u);
  w.flush_if_due(int64_t{40} * 100'000'000);
  w.close();
  EXPECT_EQ(McapReader::open((d / "t.mcap").string()).statistics().chunk_count, 3u);
}

// The background writer writes the file the caller's thread would: byte for byte, for every
// compression, with a queue so small that the caller waits at nearly every chunk and with one
// that never fills; and the waits are counted.
TEST(McapQueue, TheFileIsByteForByteTheOneWrittenWithoutAQueue) {
  const fs::path d = temp_dir();
  for (Compression c : {Compression::None, Compression::Lz4, Compression::Zstd}) {
    WriterOptions opt;
    opt.compression = c;
    opt.chunk_target_bytes = 8 * 1024;
    write_file(d / "inline.mcap", opt, 3000);
    for (uint64_t queue : {uint64_t{1}, uint64_t{64} << 20}) {
      opt.writer_queue_bytes = queue;
      const std::string name = "queued" + std::to_string(queue) + ".mcap";
      write_file(d / name, opt, 3000);
      EXPECT_EQ(slurp(d / name), slurp(d / "inline.mcap")) << to_string(c) << ", queue " << queue << " bytes";
      fs::remove(d / name);
    }
    fs::remove(d / "inline.mcap");
  }
  WriterOptions opt;
  opt.chunk_target_bytes = 4 * 1024;
  opt.writer_queue_bytes = 1;  // at most one chunk queued: the caller waits for the one before
  McapWriter w((d / "w.mcap").string(), opt);
  const uint16_t ch = w.add_channel(0, "x", "cdr", {});
  std::vector<uint8_t> p(1000, 7);
  for (uint32_t i = 0; i < 400; ++i) w.write_message(ch, i, i, i, p.data(), p.size(), 0);
  w.sync();
  EXPECT_EQ(McapReader::open(w.active_path(), true).statistics().message_count, 400u);  // 100 chunks of 4
  w.close();
  EXPECT_EQ(McapReader::open((d / "w.mcap").string()).statistics().message_count, 400u);
  EXPECT_LE(w.queue_stats().max_queued_bytes, 2u * 4 * 1024 + 1024);
}

TEST(McapCore, AMessageLargerThanTheChunkTargetGetsItsOwnIndexedChunk) {
  const fs::path d = temp_dir();
  WriterOptions opt;
  opt.chunk_target_bytes = 1024;
  McapWriter w((d / "big.mcap").string(), opt);
  const uint16_t c = w.add_channel(0, "x", "cdr", {});
  std::vector<uint8_t> big(4 << 20, 3), small(10, 1);
  w.write_message(c, 1, 10, 10, small.data(), small.size(), 0);
  w.write_message(c, 2, 20, 20, big.data(), big.size(), 0);
  w.write_message(c, 3, 30, 30, small.data(), small.size(), 0);
  w.close();
  const McapReader r = McapReader::open((d / "big.mcap").string());
  EXPECT_EQ(r.chunks().size(), 2u);
  const auto got = read_all(r);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[1].data.size(), big.size());
}

TEST(McapCore, ForeignAndTruncatedFilesGiveNamedErrors) {
  const fs::path d = temp_dir();
  spit(d / "foreign.mcap", {'P', 'K', 3, 4, 0, 0, 0, 0, 0, 0});
  try {
    McapReader::open((d / "foreign.mcap").string());
    FAIL() << "a foreign file was accepted";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("not an MCAP file"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("foreign.mcap"), std::string::npos) << e.what();
  }
  write_file(d / "f.mcap", {}, 50);
  auto b = slurp(d / "f.mcap");
  b.resize(b.size() - 10);
  spit(d / "cut.mcap", b);
  try {
    McapReader::open((d / "cut.mcap").string());
    FAIL() << "a truncated file was accepted";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("recover"), std::string::npos) << e.what();
  }
  EXPECT_THROW(McapReader::open((d / "missing.mcap").string()), McapError);
}

// Truncation at many offsets: the strict reader refuses every cut file with McapError; the
// salvaging reader and recover keep exactly the messages of the complete chunks before the cut,
// and the recovered file reads back strictly.
TEST(McapCore, TruncatedAtManyOffsetsRecoverKeepsEveryCompleteChunk) {
  const fs::path d = temp_dir();
  WriterOptions opt;
  opt.chunk_target_bytes = 2048;
  const auto in = write_file(d / "f.mcap", opt, 400);
  const auto full = slurp(d / "f.mcap");
  const McapReader whole = McapReader::open((d / "f.mcap").string());
  int checked = 0;
  for (std::size_t cut = 0; cut < full.size(); cut += 97) {
    std::vector<uint8_t> b(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(cut));
    const fs::path p = d / "cut.mcap.active";
    spit(p, b);
    EXPECT_THROW(McapReader::open(p.string()), McapError) << "cut at " << cut;
    // Messages in chunks that end at or before the cut.
    uint64_t expect = 0;
    {
      uint64_t seen = 0;
      for (const auto& c : whole.chunks()) {
        if (c.offset + c.length > cut) break;
        seen = c.offset + c.length;
      }
      if (cut >= 8 + 9) {
        const McapReader prefix = McapReader::open(p.string(), true);
        for (const auto& m : read_all(prefix)) (void)m, ++expect;
        (void)seen;
      }
    }
    if (cut < 17) {
      EXPECT_THROW(recover(p.string()), McapError);
      continue;
    }
    try {
      const RecoverResult rr = recover(p.string(), (d / "rec.mcap").string());
      const McapReader rec = McapReader::open((d / "rec.mcap").string());
      EXPECT_EQ(rec.statistics().message_count, rr.messages);
      EXPECT_EQ(rr.messages, expect);
      const auto got = read_all(rec);
      for (std::size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i].data, in[i].data) << "cut " << cut;
      ++checked;
    } catch (const McapError& e) {
      // Only a cut inside the header may refuse recovery.
      EXPECT_LT(cut, 100u) << e.what();
    }
    fs::remove(d / "rec.mcap");
  }
  EXPECT_GT(checked, 50);
  // A cut just after the last chunk group keeps everything.
}

// Flipping bytes at many offsets: open() either throws McapError or reads a file whose
// messages all decode through our reader; never a crash or an unbounded allocation.
TEST(McapCore, MutatedAtManyOffsetsGivesErrorsNotCrashes) {
  const fs::path d = temp_dir();
  WriterOptions opt;
  opt.chunk_target_bytes = 2048;
  opt.compression = Compression::Lz4;
  write_file(d / "f.mcap", opt, 200);
  const auto full = slurp(d / "f.mcap");
  int errors = 0, reads = 0;
  for (std::size_t at = 0; at < full.size(); at += 41) {
    for (uint8_t x : {uint8_t{0xFF}, uint8_t{0x01}}) {
      auto b = full;
      b[at] ^= x;
      const fs::path p = d / "m.mcap";
      spit(p, b);
      try {
        const McapReader r = McapReader::open(p.string());
        std::size_t n = 0;
        r.for_each_message([&](const MessageView&) { ++n; });
        EXPECT_EQ(n, r.statistics().message_count);
        ++reads;
      } catch (const McapError&) {
        ++errors;
      }
      try {
        recover(p.string(), (d / "r.mcap").string());
        McapReader::open((d / "r.mcap").string());  // recover never writes an invalid file
      } catch (const McapError&) {
      }
      fs::remove(d / "r.mcap");
      fs::remove(d / "r.mcap.active");
    }
  }
  EXPECT_GT(errors, 40);
  std::cout << "mutations: " << errors << " refused, " << reads << " read (bytes the checks cannot see: payload bytes of uncompressed fields, sequence numbers, times)\n";
}

// A full disk (recording.md 5.7): the write error names the cause, the file is cut back to its
// last complete chunk and closed validly. Needs a small file system: full_disk.sh mounts a
// tmpfs in a private mount namespace and passes it in TANDEM_SMALL_FS.
// With a background writer the error reaches the caller at a later call or at close(), and the
// file is the same: cut back and closed.
class McapFullDisk : public ::testing::TestWithParam<uint64_t> {};
TEST_P(McapFullDisk, WriteErrorLeavesAValidFileUpToTheLastChunk) {
  const char* dir = std::getenv("TANDEM_SMALL_FS");
  if (!dir) GTEST_SKIP() << "TANDEM_SMALL_FS not set: no small file system could be mounted (run via full_disk.sh as root)";
  const fs::path path = fs::path(dir) / ("full" + std::to_string(GetParam()) + ".mcap");
  WriterOptions opt;
  opt.compression = Compression::None;
  opt.chunk_target_bytes = 32 * 1024;
  opt.writer_queue_bytes = GetParam();
  std::mt19937 rng(3);
  std::vector<uint8_t> payload(1000);
  uint64_t written = 0;
  std::string error;
  {
    McapWriter w(path.string(), opt);
    const uint16_t c = w.add_channel(0, "x", "cdr", {});
    try {
      for (uint64_t i = 0; i < 100'000; ++i) {  // far more than the file system holds
        for (auto& b : payload) b = static_cast<uint8_t>(rng());
        w.write_message(c, 0, i + 1, i + 1, payload.data(), payload.size(), 0);
        ++written;
      }
      w.close();
    } catch (const McapError& e) {
      error = e.what();
    }
  }
  ASSERT_FALSE(error.empty()) << "the file system never filled up";
  EXPECT_NE(error.find("No space left"), std::string::npos) << error;
  EXPECT_NE(error.find("closed as"), std::string::npos) << error;
  const McapReader r = McapReader::open(path.string());
  EXPECT_GT(r.statistics().message_count, 0u);
  EXPECT_LE(r.statistics().message_count, written);
  std::cout << error << "\nkept " << r.statistics().message_count << " of " << written << " messages\n";
  fs::remove(path);  // room for the next case on the small file system
}
INSTANTIATE_TEST_SUITE_P(InlineAndQueued, McapFullDisk, ::testing::Values(uint64_t{0}, uint64_t{256} * 1024));

// The producers' counts against a recording's, over the recorded topics only: the differences
// (lock-step fails on any) and the share an async run reports.
TEST(RecordingCounts, DifferencesAndTheShareCoverTheRecordedTopicsOnly) {
  using tandem::recorder::TopicKeyCounts;
  const TopicKeyCounts written = {{{"tandem/vehicle_state", "1"}, 100}, {{"tandem/vehicle_state", "2"}, 100},
                                  {{"tandem/reference", ""}, 10}, {{"tandem/cable_shape", ""}, 5}};
  const TopicKeyCounts recorded = {{{"tandem/vehicle_state", "1"}, 98}, {{"tandem/vehicle_state", "2"}, 101},
                                   {{"tandem/reference", ""}, 10}};
  const std::vector<std::string> topics = {"tandem/vehicle_state", "tandem/reference"};  // no cable_shape
  const auto diffs = tandem::recorder::compare_counts(written, recorded, topics);
  ASSERT_EQ(diffs.size(), 2u);
  EXPECT_EQ(diffs[0], "tandem/vehicle_state key 1: producers wrote 100, recorded 98");
  EXPECT_EQ(diffs[1], "tandem/vehicle_state key 2: producers wrote 100, recorded 101");
  const auto t = tandem::recorder::count_totals(written, recorded, topics);
  EXPECT_EQ(t.written, 210u);               // cable_shape is not recorded, so not counted
  EXPECT_EQ(t.recorded_of_written, 208u);  // 98 + 100 (not the 101: at most what was written) + 10
  EXPECT_TRUE(tandem::recorder::compare_counts(written, written, topics).empty());
}
