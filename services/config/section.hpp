// Section: typed reader over one map of a config file (a service's section, a nested map,
// or one element of a list of maps), tracking the full dotted path of every key so that
// each error names file, key, line, expected and found value.
//
// Every read marks its key as consumed. finish() then throws one ConfigError listing every
// key of this map, its child maps and list elements that nothing read, each with a
// "did you mean" suggestion among the keys asked for at that level: a typo in a robot
// config is never silently ignored. Copies of a Section share the same tracking, so a
// Section can be passed by value or const reference to the code that reads it.
//
// Value rules (YAML 1.2 core schema): quoted text is always a string; an int is accepted
// where a float is expected, nothing else converts (no "5" for 5, no yes/no for bools,
// no bare numbers for strings); NaN is rejected; a key that is present with no value
// (`rate_hz:`) is an error for scalars and reads as empty for maps and lists of maps.
//
// Threading: start-up only, one thread at a time over the Sections of one file. Throws
// ConfigError for bad configuration; reads never throw anything else but std::bad_alloc.
#pragma once

#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "services/config/config_error.hpp"
#include "services/config/range.hpp"
#include "services/config/value_types.hpp"

namespace egomi::config {

namespace detail {
struct MapState;
}

class ConfigFile;

class Section {
 public:
  // Parses yaml_text (a map, or empty) as a section called name, e.g. defaults embedded in
  // code or test input; file_name stands in for the file in messages.
  static Section from_string(const std::string& yaml_text, const std::string& file_name,
                             const std::string& name = "");

  const std::string& file() const;
  const std::string& path() const;  // full dotted path of this map, "" for a document root
  int line() const;                 // 1-based line where the map starts, 0 if absent

  // Whether key is present. Does not consume it, but makes it a known name for suggestions.
  bool has(std::string_view key) const;
  // The keys present, in file order (for maps keyed by name, read with child()).
  std::vector<std::string> keys() const;

  // The value of key; ConfigError if missing, of the wrong type or outside range.
  template <ConfigValue T>
  T require(std::string_view key) const;
  template <RangedValue T>
  T require(std::string_view key, const Range& range) const;

  // The value of key, or default_value (unchecked) when key is absent. T is always
  // explicit: get<double>("rate_hz", 100).
  template <ConfigValue T>
  T get(std::string_view key, const std::type_identity_t<T>& default_value) const;
  template <RangedValue T>
  T get(std::string_view key, const std::type_identity_t<T>& default_value,
        const Range& range) const;

  // A string that must be one of allowed (an enum in the file); the error lists allowed.
  // one_of aborts if default_value is not itself allowed (a programming error).
  std::string require_one_of(std::string_view key, const std::vector<std::string>& allowed) const;
  std::string one_of(std::string_view key, const std::vector<std::string>& allowed,
                     std::string_view default_value) const;

  // A nested map. child(): ConfigError if missing; optional_child(): empty if missing.
  Section child(std::string_view key) const;
  Section optional_child(std::string_view key) const;
  // A list of maps, one Section each ("key[i]"). optional_children(): empty if missing.
  std::vector<Section> children(std::string_view key) const;
  std::vector<Section> optional_children(std::string_view key) const;

  // Throws one ConfigError for all keys under this map that nothing has read. Call once
  // the service has read its configuration. Not called by the destructor.
  void finish() const;

  // Throws a ConfigError "key '<path>.<key>': <message>" at the key's line (the section's
  // line if absent), for checks that span several keys (e.g. min_m above max_m).
  [[noreturn]] void fail(std::string_view key, const std::string& message) const;

 private:
  friend class ConfigFile;
  explicit Section(std::shared_ptr<detail::MapState> state);

  // nullopt when key is absent; defined in section_values.cpp for scalars and lists.
  template <ConfigValue T>
  requires(!ArrayValue<T>) std::optional<T> read(std::string_view key, const Range* range)
  const;
  template <ConfigValue T>
  std::optional<T> read_any(std::string_view key, const Range* range) const;
  std::optional<std::string> read_choice(std::string_view key,
                                         const std::vector<std::string>& allowed) const;
  std::vector<Section> read_children(std::string_view key, bool required) const;
  [[noreturn]] void fail_missing(std::string_view key, const std::string& expected) const;

  std::shared_ptr<detail::MapState> state_;
};

template <ConfigValue T>
std::optional<T> Section::read_any(std::string_view key, const Range* range) const {
  if constexpr (ArrayValue<T>) {
    using Element = typename T::value_type;
    std::optional<std::vector<Element>> list = read<std::vector<Element>>(key, range);
    if (!list) {
      return std::nullopt;
    }
    if (list->size() != std::tuple_size_v<T>) {
      fail(key, "expected " + type_name<T>() + ", found a list of " + std::to_string(list->size()));
    }
    T values{};
    std::move(list->begin(), list->end(), values.begin());
    return values;
  } else {
    return read<T>(key, range);
  }
}

template <ConfigValue T>
T Section::require(std::string_view key) const {
  std::optional<T> value = read_any<T>(key, nullptr);
  if (!value) {
    fail_missing(key, type_name<T>());
  }
  return *std::move(value);
}

template <RangedValue T>
T Section::require(std::string_view key, const Range& range) const {
  std::optional<T> value = read_any<T>(key, &range);
  if (!value) {
    const std::string bounds = range.describe();
    fail_missing(key, bounds.empty() ? type_name<T>() : type_name<T>() + " " + bounds);
  }
  return *std::move(value);
}

template <ConfigValue T>
T Section::get(std::string_view key, const std::type_identity_t<T>& default_value) const {
  std::optional<T> value = read_any<T>(key, nullptr);
  return value ? *std::move(value) : default_value;
}

template <RangedValue T>
T Section::get(std::string_view key, const std::type_identity_t<T>& default_value,
               const Range& range) const {
  std::optional<T> value = read_any<T>(key, &range);
  return value ? *std::move(value) : default_value;
}

}  // namespace egomi::config
