// 64-bit digests of exact bytes, part by part (XXH3-64, tandem/common/hash64.hpp): the state
// digests of the components and the configuration hash. Two agree only if every bit agrees.
#pragma once
#include <cstdint>
#include <cstring>
#include <string_view>
#include <vector>

#include "tandem/common/hash64.hpp"

namespace tandem::common {

class Digest {
 public:
  Digest& bytes(const void* data, std::size_t n) {
    h_ = hash64(data, n, h_);
    return *this;
  }
  Digest& f64(double v) { return bytes(&v, sizeof v); }
  Digest& u64(uint64_t v) { return bytes(&v, sizeof v); }
  Digest& doubles(const std::vector<double>& v) { return bytes(v.data(), v.size() * sizeof(double)); }
  Digest& text(std::string_view s) { return bytes(s.data(), s.size()); }
  uint64_t value() const { return h_; }

 private:
  uint64_t h_ = 0xcbf29ce484222325ull;  // any fixed start; kept from the FNV-1a offset basis
};

/// The digest of one string (e.g. the effective configuration's hash).
inline uint64_t text_hash64(std::string_view s) { return Digest().text(s).value(); }

}  // namespace tandem::common
