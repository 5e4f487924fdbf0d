// A vendor-neutral XCDR1 (plain CDR, little-endian) encoder and decoder for the project's own
// message structs, driven by their generated `visit`.
//
// Why: the recorder stores payloads exactly as they are on the wire (specs/recording.md 3.5).
// The DDS backends hand those bytes over untouched (ErasedReader::take_raw); the in-process
// local transport never serialises, so it produces the same bytes here, and replay turns
// recorded bytes back into structs here. Every project type is @final without @optional, so
// both Fast DDS 2.9 and Cyclone DDS 0.10 use exactly this encoding (recording.md 4.2, 4.4); the
// cross-vendor tests compare it byte for byte with what each vendor puts on the wire.
//
// Layout: 4-byte encapsulation header 00 01 00 00 (CDR_LE), then the body; every primitive is
// aligned to its size (8 for 64-bit) measured from the first body byte; strings are u32 length
// including the NUL, bytes, NUL; sequences u32 count then elements; arrays elements only; enums
// int32; booleans one byte. The payload is padded to a multiple of 4, the count in the options
// byte (Cyclone's convention; Fast DDS 2.9 pads too but leaves the options 0, which the decoder
// accepts).
#pragma once
#include <array>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "tandem/transport/container_traits.hpp"

namespace tandem::transport::xcdr1 {

/// A payload that does not decode; the message names the type, the field and the offset.
class DecodeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {

template <class T>
concept Struct = requires { T::kTypeName; };

class Encoder {
 public:
  explicit Encoder(std::vector<uint8_t>& out) : out_(out) {}
  void align(std::size_t n) {
    while ((out_.size() - 4) % n != 0) out_.push_back(0);
  }
  template <class P>
  void prim(P v) {
    align(sizeof(P));
    const std::size_t at = out_.size();
    out_.resize(at + sizeof(P));
    std::memcpy(out_.data() + at, &v, sizeof(P));  // little-endian host (checked below)
  }
  template <class F>
  void value(const F& f) {
    if constexpr (std::is_same_v<F, bool>) {
      out_.push_back(f ? 1 : 0);
    } else if constexpr (std::is_enum_v<F>) {
      prim(static_cast<int32_t>(f));
    } else if constexpr (std::is_arithmetic_v<F>) {
      prim(f);
    } else if constexpr (std::is_same_v<F, std::string>) {
      prim(static_cast<uint32_t>(f.size() + 1));
      out_.insert(out_.end(), f.begin(), f.end());
      out_.push_back(0);
    } else if constexpr (is_vector<F>::value) {
      prim(static_cast<uint32_t>(f.size()));
      for (const auto& e : f) value(e);
    } else if constexpr (is_array<F>::value) {
      for (const auto& e : f) value(e);
    } else {
      static_assert(Struct<F>, "xcdr1: unsupported field type");
      F::visit(f, [&](const auto&, const auto& field) { value(field); });
    }
  }

 private:
  std::vector<uint8_t>& out_;
};

class Decoder {
 public:
  Decoder(const uint8_t* body, std::size_t size, const char* type) : p_(body), size_(size), type_(type) {}
  [[noreturn]] void fail(const std::string& what) const {
    throw DecodeError(std::string("xcdr1: ") + type_ + ": field '" + field_ + "' at payload offset " +
                      std::to_string(pos_ + 4) + ": " + what);
  }
  void align(std::size_t n) {
    const std::size_t pad = (n - pos_ % n) % n;
    need(pad);
    pos_ += pad;
  }
  void need(std::size_t n) const {
    if (size_ - pos_ < n) fail("payload ends early (" + std::to_string(size_ - pos_) + " bytes left, " + std::to_string(n) + " needed)");
  }
  template <class P>
  P prim() {
    align(sizeof(P));
    need(sizeof(P));
    P v;
    std::memcpy(&v, p_ + pos_, sizeof(P));
    pos_ += sizeof(P);
    return v;
  }
  template <class F>
  void value(F& f, std::size_t bound) {
    if constexpr (std::is_same_v<F, bool>) {
      need(1);
      const uint8_t b = p_[pos_++];
      if (b > 1) fail("boolean byte " + std::to_string(b));
      f = b == 1;
    } else if constexpr (std::is_enum_v<F>) {
      const int32_t v = prim<int32_t>();
      if (v < 0 || v >= enum_value_count(F{})) fail("enum value " + std::to_string(v) + " out of range");
      f = static_cast<F>(v);
    } else if constexpr (std::is_arithmetic_v<F>) {
      f = prim<F>();
    } else if constexpr (std::is_same_v<F, std::string>) {
      const uint32_t n = prim<uint32_t>();
      if (n == 0) fail("string length 0 (the length includes the NUL)");
      need(n);
      if (p_[pos_ + n - 1] != 0) fail("string not NUL-terminated");
      if (bound != 0 && n - 1 > bound) fail("string of " + std::to_string(n - 1) + " bytes exceeds its bound " + std::to_string(bound));
      f.assign(reinterpret_cast<const char*>(p_ + pos_), n - 1);
      if (f.find('\0') != std::string::npos) fail("NUL inside the string");
      pos_ += n;
    } else if constexpr (is_vector<F>::value) {
      const uint32_t n = prim<uint32_t>();
      if (bound != 0 && n > bound) fail("sequence of " + std::to_string(n) + " elements exceeds its bound " + std::to_string(bound));
      if (n > size_ - pos_) fail("sequence count " + std::to_string(n) + " exceeds the payload");
      f.resize(n);
      for (auto& e : f) value(e, 0);
    } else if constexpr (is_array<F>::value) {
      for (auto& e : f) value(e, 0);
    } else {
      F::visit(f, [&](const auto& info, auto& field) {
        const std::string outer = field_;
        field_ = outer.empty() ? info.name : outer + "." + info.name;
        value(field, info.bound);
        field_ = outer;
      });
    }
  }
  std::size_t left() const { return size_ - pos_; }

 private:
  const uint8_t* p_;
  std::size_t size_;
  std::size_t pos_ = 0;
  const char* type_;
  std::string field_;
};

inline bool little_endian_host() {
  const uint16_t one = 1;
  uint8_t b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

}  // namespace detail

/// The encapsulation header this encoder writes: CDR_LE; byte 3 then carries the padding count.
inline constexpr uint8_t kHeader[4] = {0x00, 0x01, 0x00, 0x00};

/// The complete payload (header and body) of `sample` into `out` (cleared first), padded to a
/// multiple of 4 with the count in the options, as XTypes 1.3 and Cyclone DDS do.
template <class T>
void encode(const T& sample, std::vector<uint8_t>& out) {
  static_assert(detail::Struct<T>);
  if (!detail::little_endian_host()) throw std::logic_error("xcdr1: big-endian hosts are not supported");
  out.assign(kHeader, kHeader + 4);
  detail::Encoder(out).value(sample);
  const std::size_t pad = (4 - out.size() % 4) % 4;
  out.insert(out.end(), pad, 0);
  out[3] = static_cast<uint8_t>(pad);
}

template <class T>
std::vector<uint8_t> encode(const T& sample) {
  std::vector<uint8_t> out;
  encode(sample, out);
  return out;
}

/// Decodes a complete payload into `sample`. Accepts CDR_LE (00 01) with up to 3 trailing
/// padding bytes (as the options bytes of Cyclone announce); anything else is a DecodeError.
template <class T>
void decode(const uint8_t* data, std::size_t size, T& sample) {
  static_assert(detail::Struct<T>);
  if (size < 4) throw DecodeError(std::string("xcdr1: ") + T::kTypeName + ": payload of " + std::to_string(size) + " bytes has no encapsulation header");
  if (data[0] != 0 || data[1] != 1)
    throw DecodeError(std::string("xcdr1: ") + T::kTypeName + ": encapsulation " + std::to_string(data[0]) + " " +
                      std::to_string(data[1]) + " is not CDR_LE (00 01)");
  detail::Decoder d(data + 4, size - 4, T::kTypeName);
  d.value(sample, 0);
  // Trailing padding to a multiple of 4: Cyclone announces it in the options (XTypes 1.3),
  // Fast DDS 2.9 pads without announcing it (options 0). More than 3 bytes is not padding.
  const std::size_t announced = data[3] & 3u;
  if (d.left() > 3 || (announced != 0 && d.left() != announced))
    throw DecodeError(std::string("xcdr1: ") + T::kTypeName + ": " + std::to_string(d.left()) +
                      " bytes after the last field (options announce " + std::to_string(announced) + " padding bytes)");
}

}  // namespace tandem::transport::xcdr1
