#pragma once
/// @file
/// The names of an enum's values, defined once beside the enum and used by every reader and writer: the
/// YAML configuration, the recorded streams, the CLI's text and JSON, and `to_string`.
///
/// An enum opts in with a specialisation next to its definition:
///
/// @code
///   enum class UnseenTiles { skip, penalty };
///   template <>
///   struct EnumNames<UnseenTiles> {
///     static constexpr std::array<std::pair<const char*, UnseenTiles>, 2> values{{
///         {"skip", UnseenTiles::skip}, {"penalty", UnseenTiles::penalty}}};
///   };
/// @endcode
///
/// `values` lists every enumerator exactly once, in declaration order, with its spelling in files (the
/// enumerator's own name). A stream that stores an enum as its index into `values` therefore reads back
/// the same value on any build, and a value outside the table is detected rather than cast.

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

namespace reorient {

/// Primary template: not defined, so that using an enum without names fails to compile.
template <class E>
struct EnumNames;

namespace detail {
template <class E, class = void>
struct has_enum_names : std::false_type {};
template <class E>
struct has_enum_names<E, std::void_t<decltype(EnumNames<E>::values)>> : std::true_type {};
}  // namespace detail

/// Whether `E` has an EnumNames specialisation.
template <class E>
inline constexpr bool has_enum_names_v = detail::has_enum_names<E>::value;

/// The file spelling of `e`; "?" for a value outside the table (a corrupted cast, never a declared one).
template <class E, class = std::enable_if_t<has_enum_names_v<E>>>
constexpr const char* to_string(E e) {
  for (const auto& [name, value] : EnumNames<E>::values)
    if (value == e) return name;
  return "?";
}

/// The value spelt `name` (case-sensitive), or nullopt.
template <class E>
std::optional<E> enum_from_string(std::string_view name) {
  for (const auto& [text, value] : EnumNames<E>::values)
    if (name == text) return value;
  return std::nullopt;
}

/// The value at `index` of the table (streams store enums as this index), or nullopt.
template <class E>
std::optional<E> enum_from_index(std::size_t index) {
  if (index >= EnumNames<E>::values.size()) return std::nullopt;
  return EnumNames<E>::values[index].second;
}

/// The index of `e` in the table (its position in declaration order).
template <class E>
constexpr std::size_t enum_index(E e) {
  for (std::size_t i = 0; i < EnumNames<E>::values.size(); ++i)
    if (EnumNames<E>::values[i].second == e) return i;
  return EnumNames<E>::values.size();
}

/// "a, b, c": the allowed spellings, for error messages.
template <class E>
std::string enum_name_list() {
  std::string out;
  for (const auto& [name, value] : EnumNames<E>::values) {
    (void)value;
    if (!out.empty()) out += ", ";
    out += name;
  }
  return out;
}

}  // namespace reorient
