// Names of enumerators kept in one table per enum, so that printing and parsing read the same
// table: `constexpr EnumName<Kind> kKindNames[] = {{Kind::a, "a"}, ...};`.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace uap::core {

template <class E>
struct EnumName {
  E value;
  std::string_view name;
};

/// The table's name of `value`, or `unknown` when the table lacks it.
template <class E, std::size_t N>
[[nodiscard]] constexpr std::string_view enum_name(const EnumName<E> (&names)[N], E value, std::string_view unknown) {
  for (const auto& n : names) {
    if (n.value == value) return n.name;
  }
  return unknown;
}

/// The enumerator named `name`, or nothing.
template <class E, std::size_t N>
[[nodiscard]] constexpr std::optional<E> enum_from_name(const EnumName<E> (&names)[N], std::string_view name) {
  for (const auto& n : names) {
    if (n.name == name) return n.value;
  }
  return std::nullopt;
}

/// "a, b, c": the valid names, for error messages.
template <class E, std::size_t N>
[[nodiscard]] std::string enum_names_list(const EnumName<E> (&names)[N]) {
  std::string out;
  for (const auto& n : names) {
    if (!out.empty()) out += ", ";
    out += n.name;
  }
  return out;
}

}  // namespace uap::core
