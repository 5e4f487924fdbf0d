// Compile-time dispatch from a type name to the generated struct, over tandem::msg::TopicTypes,
// so generic tools (wire probe, bus self-check, recorder) handle every topic type without
// listing them.
#pragma once
#include <cstddef>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>

#include "tandem/msg/messages.hpp"

namespace tandem::transport {

template <class T>
struct TypeTag {
  using type = T;
};

namespace detail {
template <class F, std::size_t... I>
bool dispatch_topic_type(std::string_view type_name, F&& f, std::index_sequence<I...>) {
  return ((type_name == std::tuple_element_t<I, msg::TopicTypes>::kTypeName
               ? (f(TypeTag<std::tuple_element_t<I, msg::TopicTypes>>{}), true)
               : false) ||
          ...);
}
template <class F, std::size_t... I>
void each_topic_type(F&& f, std::index_sequence<I...>) {
  (f(TypeTag<std::tuple_element_t<I, msg::TopicTypes>>{}), ...);
}
}  // namespace detail

/// Calls f(TypeTag<T>{}) for the topic type T whose kTypeName is `type_name`; false if none.
template <class F>
bool with_topic_type(std::string_view type_name, F&& f) {
  return detail::dispatch_topic_type(type_name, std::forward<F>(f),
                                     std::make_index_sequence<std::tuple_size_v<msg::TopicTypes>>{});
}

/// Calls f(TypeTag<T>{}) for every topic type, in IDL order.
template <class F>
void for_each_topic_type(F&& f) {
  detail::each_topic_type(std::forward<F>(f), std::make_index_sequence<std::tuple_size_v<msg::TopicTypes>>{});
}

}  // namespace tandem::transport
