// Traits for the containers the generated message structs use (IDL sequences are std::vector,
// IDL arrays std::array), shared by the XCDR1 codec and the transport tests' sample fillers.
#pragma once
#include <array>
#include <cstddef>
#include <type_traits>
#include <vector>

namespace tandem::transport {

template <class T>
struct is_vector : std::false_type {};
template <class E, class A>
struct is_vector<std::vector<E, A>> : std::true_type {};
template <class T>
struct is_array : std::false_type {};
template <class E, std::size_t N>
struct is_array<std::array<E, N>> : std::true_type {};

}  // namespace tandem::transport
