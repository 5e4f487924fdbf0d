// Byte-level helpers shared by the MCAP writer and reader (little-endian, no padding).
#pragma once
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "tandem/recorder/mcap.hpp"

namespace tandem::recorder::fmt {

inline constexpr uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum Op : uint8_t {
  kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04, kMessage = 0x05, kChunk = 0x06,
  kMessageIndex = 0x07, kChunkIndex = 0x08, kAttachment = 0x09, kAttachmentIndex = 0x0A,
  kStatistics = 0x0B, kMetadata = 0x0C, kMetadataIndex = 0x0D, kSummaryOffset = 0x0E, kDataEnd = 0x0F,
};

/// Appends little-endian fields to a byte string.
struct Out {
  std::string& b;
  void u8(uint8_t v) { b.push_back(static_cast<char>(v)); }
  void u16(uint16_t v) { raw(&v, 2); }
  void u32(uint32_t v) { raw(&v, 4); }
  void u64(uint64_t v) { raw(&v, 8); }
  void raw(const void* p, std::size_t n) { b.append(static_cast<const char*>(p), n); }  // host is little-endian
  void str(const std::string& s) {
    u32(static_cast<uint32_t>(s.size()));
    b.append(s);
  }
  void map(const StringMap& m) {
    std::string body;
    Out o{body};
    for (const auto& [k, v] : m) {
      o.str(k);
      o.str(v);
    }
    u32(static_cast<uint32_t>(body.size()));
    b.append(body);
  }
  /// Starts a record: opcode and a length placeholder; end_record() fills the length.
  std::size_t begin_record(uint8_t op) {
    u8(op);
    const std::size_t at = b.size();
    u64(0);
    return at;
  }
  void end_record(std::size_t at) {
    const uint64_t len = b.size() - at - 8;
    std::memcpy(&b[at], &len, 8);
  }
};

/// Reads little-endian fields from [p, end); every read is bounds-checked and throws McapError
/// with `what` and the absolute offset.
struct In {
  const uint8_t* p;
  const uint8_t* end;
  const uint8_t* base;  // for offsets in messages
  std::string what;
  uint64_t base_offset = 0;

  [[noreturn]] void fail(const std::string& msg) const {
    throw McapError(what + ": offset " + std::to_string(base_offset + static_cast<uint64_t>(p - base)) + ": " + msg);
  }
  void need(std::size_t n) const {
    if (static_cast<std::size_t>(end - p) < n) fail("record too short (needs " + std::to_string(n) + " more bytes)");
  }
  uint8_t u8() { need(1); return *p++; }
  uint16_t u16() { uint16_t v; need(2); std::memcpy(&v, p, 2); p += 2; return v; }
  uint32_t u32() { uint32_t v; need(4); std::memcpy(&v, p, 4); p += 4; return v; }
  uint64_t u64() { uint64_t v; need(8); std::memcpy(&v, p, 8); p += 8; return v; }
  std::string str() {
    const uint32_t n = u32();
    need(n);
    std::string s(reinterpret_cast<const char*>(p), n);
    p += n;
    return s;
  }
  StringMap map() {
    const uint32_t n = u32();
    need(n);
    In sub{p, p + n, base, what, base_offset};
    p += n;
    StringMap m;
    while (sub.p < sub.end) {
      std::string k = sub.str();
      std::string v = sub.str();
      if (!m.emplace(std::move(k), std::move(v)).second) sub.fail("duplicate map key");
    }
    return m;
  }
  std::size_t left() const { return static_cast<std::size_t>(end - p); }
};

/// Chunk compression (lz4 frame / zstd frame) and decompression to a known size.
std::string compress(Compression c, int zstd_level, const std::string& in);
/// Throws McapError(`what` ...) when the bytes do not decompress to exactly `size` bytes.
std::vector<uint8_t> decompress(const std::string& compression, const uint8_t* in, std::size_t n, uint64_t size,
                                const std::string& what);

}  // namespace tandem::recorder::fmt
