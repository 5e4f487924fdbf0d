// 64-bit hashing of exact bytes for the state digests: XXH3-64 (libxxhash-dev, inlined, so
// nothing to link). Two inputs hash equal only if every byte agrees, as far as a 64-bit hash
// can tell; XXH3 reads 16-64 bytes per round where byte-wise FNV-1a took one multiply per byte.
#pragma once
#include <cstddef>
#include <cstdint>

#define XXH_INLINE_ALL
#include <xxhash.h>

namespace tandem::common {

/// XXH3-64 of `n` bytes at `data`, seeded: chaining h = hash64(part, n, h) digests a sequence
/// of parts (the result depends on where the parts are split, so every caller splits the same).
inline uint64_t hash64(const void* data, std::size_t n, uint64_t seed = 0) {
  return XXH3_64bits_withSeed(data, n, seed);
}

}  // namespace tandem::common
