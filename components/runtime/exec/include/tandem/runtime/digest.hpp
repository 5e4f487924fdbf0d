// 64-bit state digests for the lock-step Progress stream: FNV-1a over the exact bytes, so two
// runs agree only if every bit of the state agrees.
#pragma once
#include <cstdint>
#include <cstring>
#include <string_view>
#include <vector>

namespace tandem::runtime {

class Digest {
 public:
  Digest& bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) {
      h_ ^= p[i];
      h_ *= 0x100000001b3ull;
    }
    return *this;
  }
  Digest& f64(double v) { return bytes(&v, sizeof v); }
  Digest& u64(uint64_t v) { return bytes(&v, sizeof v); }
  Digest& doubles(const std::vector<double>& v) { return bytes(v.data(), v.size() * sizeof(double)); }
  Digest& text(std::string_view s) { return bytes(s.data(), s.size()); }
  uint64_t value() const { return h_; }

 private:
  uint64_t h_ = 0xcbf29ce484222325ull;
};

inline uint64_t fnv1a64(std::string_view s) { return Digest().text(s).value(); }

}  // namespace tandem::runtime
