// Generic helpers over the generated message structs (tandem/msg/messages.hpp), driven by
// each struct's `visit`: fill a sample with random values within its IDL bounds, and compare
// two samples bit for bit (so -0.0 and NaN payloads count). The bus self-check and the wire
// probe make their samples with them (sample_plan.hpp), and every converter round-trip test
// uses them, so no code lists a struct's fields by hand.
#pragma once
#include <array>
#include <cstdint>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

namespace tandem::transport {

template <class T, class = void>
struct is_message : std::false_type {};
template <class T>
struct is_message<T, std::void_t<decltype(T::kTypeName)>> : std::true_type {};

/// Upper bound on generated sequence and string lengths for unbounded fields, and a cap
/// for bounded ones (keeps samples small enough to stay unfragmented unless asked).
struct FillLimits {
  std::size_t max_sequence = 8;
  std::size_t max_string = 24;
};

template <class T>
void fill_random(T& value, std::mt19937_64& rng, const FillLimits& lim = {}, std::size_t bound = 0);

namespace detail {
inline double random_finite_double(std::mt19937_64& rng) {
  // Random bit patterns with a finite exponent: every mantissa bit and the sign bit vary.
  for (;;) {
    uint64_t bits = rng();
    double d;
    std::memcpy(&d, &bits, sizeof d);
    if (std::isfinite(d)) return d;
  }
}
}  // namespace detail

template <class T>
void fill_random(T& value, std::mt19937_64& rng, const FillLimits& lim, std::size_t bound) {
  if constexpr (std::is_same_v<T, bool>) {
    value = (rng() & 1u) != 0;
  } else if constexpr (std::is_same_v<T, double>) {
    value = detail::random_finite_double(rng);
  } else if constexpr (std::is_same_v<T, float>) {
    value = static_cast<float>(std::uniform_real_distribution<double>(-1e6, 1e6)(rng));
  } else if constexpr (std::is_enum_v<T>) {
    value = static_cast<T>(rng() % static_cast<uint64_t>(enum_value_count(T{})));
  } else if constexpr (std::is_integral_v<T>) {
    value = static_cast<T>(rng());
  } else if constexpr (std::is_same_v<T, std::string>) {
    std::size_t cap = bound ? std::min(bound, lim.max_string) : lim.max_string;
    value.resize(rng() % (cap + 1));
    for (char& c : value) c = static_cast<char>('a' + rng() % 26);
  } else if constexpr (is_message<T>::value) {
    T::visit(value, [&](const auto& info, auto& field) { fill_random(field, rng, lim, info.bound); });
  } else {
    // std::array or std::vector
    using E = typename T::value_type;
    if constexpr (std::is_same_v<T, std::vector<E>>) {
      std::size_t cap = bound ? std::min(bound, lim.max_sequence) : lim.max_sequence;
      value.resize(rng() % (cap + 1));
    }
    for (auto& e : value) fill_random(e, rng, lim, 0);
  }
}

/// True when every field of a and b has the same bits (doubles compared by representation).
template <class T>
bool bit_equal(const T& a, const T& b) {
  if constexpr (std::is_floating_point_v<T>) {
    return std::memcmp(&a, &b, sizeof(T)) == 0;
  } else if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T> || std::is_same_v<T, std::string>) {
    return a == b;
  } else if constexpr (is_message<T>::value) {
    bool eq = true;
    // visit a, and walk b alongside by field index
    std::vector<const void*> bf;
    T::visit(b, [&](const auto&, const auto& field) { bf.push_back(&field); });
    std::size_t i = 0;
    T::visit(a, [&](const auto&, const auto& field) {
      using F = std::decay_t<decltype(field)>;
      eq = eq && bit_equal(field, *static_cast<const F*>(bf[i]));
      ++i;
    });
    return eq;
  } else {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (!bit_equal(a[i], b[i])) return false;
    return true;
  }
}

}  // namespace tandem::transport
