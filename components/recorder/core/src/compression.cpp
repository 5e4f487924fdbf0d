// Chunk compression with Debian's liblz4 (frame format) and libzstd (one frame per chunk),
// as recording.md 2.7 requires; CRC-32 as MCAP uses it (2.6).
#include <lz4frame.h>
#include <zstd.h>

#include <array>
#include <cstring>

#include "mcap_format.hpp"

namespace tandem::recorder {

// Slicing-by-8 (eight tables, eight bytes per step): the same CRC as the bytewise loop, about
// five times faster; it runs over every chunk the recorder writes.
uint32_t crc32(const uint8_t* data, std::size_t size, uint32_t crc) {
  static const std::array<std::array<uint32_t, 256>, 8> t = [] {
    std::array<std::array<uint32_t, 256>, 8> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[0][i] = c;
    }
    for (std::size_t k = 1; k < 8; ++k)
      for (uint32_t i = 0; i < 256; ++i) t[k][i] = (t[k - 1][i] >> 8) ^ t[0][t[k - 1][i] & 0xFF];
    return t;
  }();
  crc = ~crc;
  std::size_t i = 0;
  for (; i + 8 <= size; i += 8) {
    uint32_t lo, hi;
    std::memcpy(&lo, data + i, 4);  // the host is little-endian (mcap_format.hpp)
    std::memcpy(&hi, data + i + 4, 4);
    lo ^= crc;
    crc = t[7][lo & 0xFF] ^ t[6][(lo >> 8) & 0xFF] ^ t[5][(lo >> 16) & 0xFF] ^ t[4][lo >> 24] ^ t[3][hi & 0xFF] ^
          t[2][(hi >> 8) & 0xFF] ^ t[1][(hi >> 16) & 0xFF] ^ t[0][hi >> 24];
  }
  for (; i < size; ++i) crc = t[0][(crc ^ data[i]) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

const char* to_string(Compression c) {
  switch (c) {
    case Compression::None: return "";
    case Compression::Lz4: return "lz4";
    case Compression::Zstd: return "zstd";
  }
  return "";
}

std::optional<Compression> parse_compression(std::string_view t) {
  if (t == "none" || t.empty()) return Compression::None;
  if (t == "lz4") return Compression::Lz4;
  if (t == "zstd") return Compression::Zstd;
  return std::nullopt;
}

namespace fmt {

std::string compress(Compression c, int zstd_level, const std::string& in) {
  std::string out;
  if (c == Compression::Zstd) {
    out.resize(ZSTD_compressBound(in.size()));
    const std::size_t n = ZSTD_compress(out.data(), out.size(), in.data(), in.size(), zstd_level);
    if (ZSTD_isError(n)) throw McapError(std::string("zstd compression failed: ") + ZSTD_getErrorName(n));
    out.resize(n);
  } else if (c == Compression::Lz4) {
    LZ4F_preferences_t prefs{};
    prefs.frameInfo.contentSize = in.size();
    out.resize(LZ4F_compressFrameBound(in.size(), &prefs));
    const std::size_t n = LZ4F_compressFrame(out.data(), out.size(), in.data(), in.size(), &prefs);
    if (LZ4F_isError(n)) throw McapError(std::string("lz4 compression failed: ") + LZ4F_getErrorName(n));
    out.resize(n);
  }
  return out;
}

std::vector<uint8_t> decompress(const std::string& compression, const uint8_t* in, std::size_t n, uint64_t size,
                                const std::string& what) {
  // Guard the allocation: a corrupt size must give an error, not an out-of-memory abort.
  if (size > (uint64_t{1} << 32)) throw McapError(what + ": uncompressed size " + std::to_string(size) + " is implausible");
  std::vector<uint8_t> out(size);
  if (compression.empty()) {
    if (n != size) throw McapError(what + ": uncompressed chunk holds " + std::to_string(n) + " bytes, header says " + std::to_string(size));
    std::copy(in, in + n, out.begin());
  } else if (compression == "zstd") {
    const std::size_t r = ZSTD_decompress(out.data(), out.size(), in, n);
    if (ZSTD_isError(r)) throw McapError(what + ": zstd: " + ZSTD_getErrorName(r));
    if (r != size) throw McapError(what + ": zstd frame holds " + std::to_string(r) + " bytes, header says " + std::to_string(size));
  } else if (compression == "lz4") {
    LZ4F_dctx* ctx = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) throw McapError(what + ": lz4 context");
    std::size_t src = n, dst = out.size(), done_in = 0, done_out = 0, r = 1;
    while (r != 0 && done_in < n) {
      src = n - done_in;
      dst = out.size() - done_out;
      r = LZ4F_decompress(ctx, out.data() + done_out, &dst, in + done_in, &src, nullptr);
      if (LZ4F_isError(r)) {
        const std::string e = LZ4F_getErrorName(r);
        LZ4F_freeDecompressionContext(ctx);
        throw McapError(what + ": lz4: " + e);
      }
      done_in += src;
      done_out += dst;
      if (src == 0 && dst == 0) break;
    }
    LZ4F_freeDecompressionContext(ctx);
    if (r != 0 || done_out != size)
      throw McapError(what + ": lz4 frame incomplete or holds " + std::to_string(done_out) + " bytes, header says " + std::to_string(size));
  } else {
    throw McapError(what + ": unknown chunk compression '" + compression + "'");
  }
  return out;
}

}  // namespace fmt
}  // namespace tandem::recorder
