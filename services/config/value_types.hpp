// The value types a Section can read, as concepts, and their names in error messages.
//   scalars: bool, int, std::int64_t, std::uint8_t, std::uint16_t, std::uint32_t,
//            std::uint64_t, float, double, std::string
//   lists:   std::vector<S> of any scalar S
//   arrays:  std::array<S, N> of any scalar S (the list must hold exactly N elements)
// Numeric values (every scalar but bool and string, and lists/arrays of them) accept a
// Range. Anything else fails to compile at the call site.
#pragma once

#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

namespace egomi::config {

template <typename T>
concept ScalarValue =
    std::same_as<T, bool> || std::same_as<T, int> || std::same_as<T, std::int64_t> ||
    std::same_as<T, std::uint8_t> || std::same_as<T, std::uint16_t> ||
    std::same_as<T, std::uint32_t> || std::same_as<T, std::uint64_t> || std::same_as<T, float> ||
    std::same_as<T, double> || std::same_as<T, std::string>;

template <typename T>
concept NumberValue = ScalarValue<T> && !std::same_as<T, bool> && !std::same_as<T, std::string>;

namespace detail {
template <typename T>
struct ArrayTraits : std::false_type {};
template <typename T, std::size_t N>
struct ArrayTraits<std::array<T, N>> : std::true_type {};
template <typename T>
struct VectorTraits : std::false_type {};
template <typename T>
struct VectorTraits<std::vector<T>> : std::true_type {};
}  // namespace detail

template <typename T>
concept ListValue = detail::VectorTraits<T>::value && ScalarValue<typename T::value_type>;

template <typename T>
concept ArrayValue = detail::ArrayTraits<T>::value && ScalarValue<typename T::value_type>;

template <typename T>
concept ConfigValue = ScalarValue<T> || ListValue<T> || ArrayValue<T>;

// A value that may be constrained by a Range (checked element by element for lists).
template <typename T>
concept RangedValue = NumberValue<T> ||
    ((ListValue<T> || ArrayValue<T>)&&NumberValue<typename T::value_type>);

// "a float" / "floats", "an int in [0, 255]" / "ints in [0, 255]", "a string", ...
template <ScalarValue T>
std::string scalar_type_name(bool plural) {
  if constexpr (std::same_as<T, bool>) {
    return plural ? "bools" : "a bool";
  } else if constexpr (std::same_as<T, std::string>) {
    return plural ? "strings" : "a string";
  } else if constexpr (std::floating_point<T>) {
    return plural ? "floats" : "a float";
  } else {
    std::string name = plural ? "ints" : "an int";
    if constexpr (std::same_as<T, std::uint64_t>) {
      name += " >= 0";
    } else if constexpr (!std::same_as<T, std::int64_t>) {
      name += " in [" + std::to_string(std::numeric_limits<T>::min()) + ", " +
              std::to_string(std::numeric_limits<T>::max()) + "]";
    }
    return name;
  }
}

// "a float", "a list of floats", "a list of 3 floats".
template <ConfigValue T>
std::string type_name() {
  if constexpr (ScalarValue<T>) {
    return scalar_type_name<T>(false);
  } else if constexpr (ListValue<T>) {
    return "a list of " + scalar_type_name<typename T::value_type>(true);
  } else {
    return "a list of " + std::to_string(std::tuple_size_v<T>) + " " +
           scalar_type_name<typename T::value_type>(true);
  }
}

}  // namespace egomi::config
