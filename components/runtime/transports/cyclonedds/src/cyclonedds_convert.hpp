// Element-level converters between the project's message structs (std::array, std::vector,
// std::string) and Cyclone idlc's C structs (T[N], dds_sequence_* {_maximum, _length, _buffer,
// _release}, char[N+1] for string<N>, char* for string). The generated cyclonedds_types_gen.cpp
// (idl/codegen/gen_cyclone.py) calls these once per field.
//
// Ownership: to_c writes into zeroed C memory and allocates sequence buffers and unbounded
// strings with dds_alloc / dds_string_dup; free_c releases exactly those with dds_free and leaves
// the struct zeroed. from_c reads only. A value the C type or the IDL bound cannot hold (a
// string over its bound or with an embedded NUL, a sequence over its bound, an enum out of
// range) throws TransportError naming the field path; nothing is ever truncated.
//
// Internal to the Cyclone backend: includes Cyclone headers.
#pragma once
#include <array>
#include <cstdint>
#include <cstring>
#include <new>
#include <string>
#include <type_traits>
#include <vector>

#include "dds/dds.h"
#include "tandem/transport/transport.hpp"

namespace tandem::transport::cyclonedds::conv {

/// A field path built on the stack while converting ("RunConfig.roster[3].name"); only turned
/// into a string when an error is reported.
class Path {
 public:
  static Path root(const char* type_name) { return Path(nullptr, type_name, 0, false); }
  Path child(const char* field) const { return Path(this, field, 0, false); }
  Path at(std::size_t index) const { return Path(this, nullptr, index, true); }
  std::string str() const {
    std::string s = parent_ ? parent_->str() : std::string();
    if (is_index_) return s + "[" + std::to_string(index_) + "]";
    if (parent_) s += ".";
    const char* name = name_;
    if (!parent_) {
      // root: the type's short name ("tandem::msg::RunConfig" -> "RunConfig")
      const char* last = std::strrchr(name, ':');
      if (last) name = last + 1;
    }
    return s + name;
  }

 private:
  Path(const Path* parent, const char* name, std::size_t index, bool is_index)
      : parent_(parent), name_(name), index_(index), is_index_(is_index) {}
  const Path* parent_;
  const char* name_;
  std::size_t index_;
  bool is_index_;
};

[[noreturn]] inline void throw_field(const Path& path, const std::string& what) {
  throw TransportError(path.str() + ": " + what);
}
[[noreturn]] inline void throw_enum_range(const Path& path, int32_t value, int32_t count) {
  throw_field(path, "enum value " + std::to_string(value) + " is outside [0, " + std::to_string(count) + ")");
}

inline void* checked_alloc(std::size_t bytes) {
  void* p = dds_alloc(bytes);
  if (!p) throw std::bad_alloc();
  std::memset(p, 0, bytes);
  return p;
}

// ---- primitives (identical C and C++ types; a mismatch would not compile) ----
template <class T>
  requires std::is_arithmetic_v<T>
inline void to_c(const T& in, T& out, const Path&) {
  out = in;
}
template <class T>
  requires std::is_arithmetic_v<T>
inline void from_c(const T& in, T& out) {
  out = in;
}
template <class T>
  requires std::is_arithmetic_v<T>
inline void free_c(T&) {}

// ---- strings ----
inline void check_string(const std::string& in, std::size_t bound, const Path& path) {
  if (bound != 0 && in.size() > bound)
    throw_field(path, "string of " + std::to_string(in.size()) + " bytes exceeds its bound " + std::to_string(bound));
  if (in.find('\0') != std::string::npos)
    throw_field(path, "string contains a NUL byte at offset " + std::to_string(in.find('\0')) +
                          " (DDS strings end at the first NUL; it would be truncated)");
}

/// string<N> -> char[N+1] (element form: arrays and sequences of bounded strings)
template <std::size_t M>
inline void to_c(const std::string& in, char (&out)[M], const Path& path) {
  check_string(in, M - 1, path);
  std::memcpy(out, in.data(), in.size());
  out[in.size()] = '\0';
}
template <std::size_t M>
inline void from_c(const char (&in)[M], std::string& out) {
  out.assign(in, strnlen(in, M - 1));
}
// (char[N+1] needs no freeing: the fixed-array free_c below covers it.)

/// string -> char* (owned by the C struct, dds_string_dup)
inline void to_c(const std::string& in, char*& out, const Path& path) {
  check_string(in, 0, path);
  out = dds_string_dup(in.c_str());
  if (!out) throw std::bad_alloc();
}
inline void from_c(char* const& in, std::string& out) {
  if (in)
    out.assign(in);
  else
    out.clear();
}
inline void free_c(char*& s) {
  dds_free(s);
  s = nullptr;
}

/// Field form with the IDL bound spelled out: checks that idlc's char[N+1] matches it.
template <std::size_t M>
inline void string_to_c(const std::string& in, char (&out)[M], std::size_t bound, const Path& path) {
  if (bound + 1 != M) throw_field(path, "internal: IDL bound and idlc array size disagree");
  to_c(in, out, path);
}
inline void string_to_c(const std::string& in, char*& out, std::size_t, const Path& path) { to_c(in, out, path); }
template <std::size_t M>
inline void string_from_c(const char (&in)[M], std::string& out, std::size_t) {
  from_c(in, out);
}
inline void string_from_c(char* const& in, std::string& out, std::size_t) { from_c(in, out); }
inline void string_free(char*& s) { free_c(s); }

// ---- fixed arrays: std::array<P, N> <-> C[N] ----
template <class P, class C, std::size_t N>
inline void to_c(const std::array<P, N>& in, C (&out)[N], const Path& path) {
  for (std::size_t i = 0; i < N; ++i) to_c(in[i], out[i], path.at(i));
}
template <class P, class C, std::size_t N>
inline void from_c(const C (&in)[N], std::array<P, N>& out) {
  for (std::size_t i = 0; i < N; ++i) from_c(in[i], out[i]);
}
template <class C, std::size_t N>
inline void free_c(C (&c)[N]) {
  for (std::size_t i = 0; i < N; ++i) free_c(c[i]);
}

// ---- sequences: std::vector<P> <-> dds_sequence_* ----
template <class Seq>
using seq_elem_t = std::remove_pointer_t<decltype(Seq::_buffer)>;

template <class P, class Seq>
inline void seq_to_c(const std::vector<P>& in, Seq& out, std::size_t bound, const Path& path) {
  if (bound != 0 && in.size() > bound)
    throw_field(path, "sequence of " + std::to_string(in.size()) + " elements exceeds its bound " +
                          std::to_string(bound));
  if (in.size() > UINT32_MAX) throw_field(path, "sequence longer than 2^32-1 elements");
  using E = seq_elem_t<Seq>;
  out._buffer = nullptr;
  out._maximum = out._length = 0;
  out._release = true;
  if (in.empty()) return;
  const auto n = static_cast<uint32_t>(in.size());
  out._buffer = static_cast<E*>(checked_alloc(sizeof(E) * n));
  // Set the length before filling: a throw half-way leaves zeroed (freeable) elements behind.
  out._maximum = out._length = n;
  for (uint32_t i = 0; i < n; ++i) to_c(in[i], out._buffer[i], path.at(i));
}
template <class Seq, class P>
inline void seq_from_c(const Seq& in, std::vector<P>& out) {
  out.resize(in._length);
  for (uint32_t i = 0; i < in._length; ++i) {
    if constexpr (std::is_same_v<P, bool>) {
      bool b;  // std::vector<bool> hands out proxies, not bool&
      from_c(in._buffer[i], b);
      out[i] = b;
    } else {
      from_c(in._buffer[i], out[i]);
    }
  }
}
template <class Seq>
inline void seq_free(Seq& c) {
  if (c._buffer) {
    for (uint32_t i = 0; i < c._length; ++i) free_c(c._buffer[i]);
    dds_free(c._buffer);
  }
  c._buffer = nullptr;
  c._maximum = c._length = 0;
  c._release = false;
}

}  // namespace tandem::transport::cyclonedds::conv
