// Section: typed reads of scalars and lists, with range checks, and the explicit
// instantiations for every supported value type (see value_types.hpp).
#include <cmath>
#include <limits>

#include "services/config/detail/map_state.hpp"
#include "services/config/detail/scalar.hpp"
#include "services/config/section.hpp"

namespace egomi::config {
namespace {

using detail::ScalarKind;

// Where a value sits, for its error message.
struct Where {
  const std::string& file;
  std::string path;
  int line;
};

[[noreturn]] void fail_value(const Where& where, const std::string& expected,
                             const YAML::Node& node, std::string_view hint = "") {
  throw ConfigError(ConfigIssue{where.file, where.path, where.line,
                                "key '" + where.path + "': expected " + expected + ", found " +
                                    detail::describe(node) + std::string(hint)});
}

template <ScalarValue T>
std::string expected_text(const Range* range) {
  const std::string bounds = range != nullptr ? range->describe() : std::string();
  return bounds.empty() ? type_name<T>() : type_name<T>() + " " + bounds;
}

template <ScalarValue T>
T convert_number(const YAML::Node& node, const Where& where, const Range* range) {
  const ScalarKind kind = node.IsScalar() ? detail::classify(node) : ScalarKind::kString;
  const bool numeric = node.IsScalar() && (kind == ScalarKind::kInt ||
                                           (std::floating_point<T> && kind == ScalarKind::kFloat));
  if (!numeric) {
    const bool quoted_number = node.IsScalar() && kind == ScalarKind::kString &&
                               detail::classify_plain(node.Scalar()) != ScalarKind::kString;
    fail_value(where, expected_text<T>(range), node, quoted_number ? " (remove the quotes)" : "");
  }
  T value{};
  if constexpr (std::floating_point<T>) {
    const std::optional<double> parsed = detail::parse_float(node.Scalar());
    if (parsed && std::isnan(*parsed)) {
      fail_value(where, expected_text<T>(range), node, " (NaN is not allowed)");
    }
    const bool fits =
        parsed && (std::isinf(*parsed) || std::fabs(*parsed) <= std::numeric_limits<T>::max());
    if (!fits) {
      fail_value(where, expected_text<T>(range), node, " (out of range)");
    }
    value = static_cast<T>(*parsed);
  } else if constexpr (std::is_signed_v<T>) {
    const std::optional<std::int64_t> parsed = detail::parse_int64(node.Scalar());
    if (!parsed || *parsed < std::numeric_limits<T>::min() ||
        *parsed > std::numeric_limits<T>::max()) {
      fail_value(where, expected_text<T>(range), node, " (out of range)");
    }
    value = static_cast<T>(*parsed);
  } else {
    const std::optional<std::uint64_t> parsed = detail::parse_uint64(node.Scalar());
    if (!parsed || *parsed > std::numeric_limits<T>::max()) {
      fail_value(where, expected_text<T>(range), node, " (out of range)");
    }
    value = static_cast<T>(*parsed);
  }
  if (range != nullptr && !range->contains(static_cast<double>(value))) {
    fail_value(where, expected_text<T>(range), node);
  }
  return value;
}

template <ScalarValue T>
T convert(const YAML::Node& node, const Where& where, const Range* range) {
  const bool scalar = node.IsScalar();
  const ScalarKind kind = scalar ? detail::classify(node) : ScalarKind::kNull;
  if constexpr (std::same_as<T, bool>) {
    if (!scalar || kind != ScalarKind::kBool) {
      fail_value(where, type_name<T>(), node, scalar ? " (write true or false)" : "");
    }
    return detail::parse_bool(node.Scalar());
  } else if constexpr (std::same_as<T, std::string>) {
    if (!scalar || kind != ScalarKind::kString) {
      const bool quotable = scalar && kind != ScalarKind::kNull;
      fail_value(where, type_name<T>(), node, quotable ? " (quote it to make it a string)" : "");
    }
    return node.Scalar();
  } else {
    return convert_number<T>(node, where, range);
  }
}

}  // namespace

template <ConfigValue T>
requires(!ArrayValue<T>) std::optional<T> Section::read(std::string_view key, const Range* range)
const {
  detail::MapState& state = *state_;
  state.requested.emplace(key);
  const std::optional<detail::Entry> entry = detail::find_entry(state.node, key);
  if (!entry) {
    return std::nullopt;
  }
  state.consumed.emplace(key);
  Where where{state.file, detail::join_key(state.path, key), detail::line_of(entry->key)};
  if constexpr (ListValue<T>) {
    using Element = typename T::value_type;
    if (!entry->value.IsSequence()) {
      fail_value(where, type_name<T>(), entry->value);
    }
    T values;
    for (std::size_t i = 0; i < entry->value.size(); ++i) {
      const YAML::Node element = entry->value[i];
      const Where at{state.file, detail::index_key(where.path, i),
                     std::max(where.line, detail::line_of(element))};
      values.push_back(convert<Element>(element, at, range));
    }
    return values;
  } else {
    return convert<T>(entry->value, where, range);
  }
}

template std::optional<bool> Section::read<bool>(std::string_view, const Range*) const;
template std::optional<int> Section::read<int>(std::string_view, const Range*) const;
template std::optional<std::int64_t> Section::read<std::int64_t>(std::string_view,
                                                                 const Range*) const;
template std::optional<std::uint8_t> Section::read<std::uint8_t>(std::string_view,
                                                                 const Range*) const;
template std::optional<std::uint16_t> Section::read<std::uint16_t>(std::string_view,
                                                                   const Range*) const;
template std::optional<std::uint32_t> Section::read<std::uint32_t>(std::string_view,
                                                                   const Range*) const;
template std::optional<std::uint64_t> Section::read<std::uint64_t>(std::string_view,
                                                                   const Range*) const;
template std::optional<float> Section::read<float>(std::string_view, const Range*) const;
template std::optional<double> Section::read<double>(std::string_view, const Range*) const;
template std::optional<std::string> Section::read<std::string>(std::string_view,
                                                               const Range*) const;

template std::optional<std::vector<bool>> Section::read<std::vector<bool>>(std::string_view,
                                                                           const Range*) const;
template std::optional<std::vector<int>> Section::read<std::vector<int>>(std::string_view,
                                                                         const Range*) const;
template std::optional<std::vector<std::int64_t>> Section::read<std::vector<std::int64_t>>(
    std::string_view, const Range*) const;
template std::optional<std::vector<std::uint8_t>> Section::read<std::vector<std::uint8_t>>(
    std::string_view, const Range*) const;
template std::optional<std::vector<std::uint16_t>> Section::read<std::vector<std::uint16_t>>(
    std::string_view, const Range*) const;
template std::optional<std::vector<std::uint32_t>> Section::read<std::vector<std::uint32_t>>(
    std::string_view, const Range*) const;
template std::optional<std::vector<std::uint64_t>> Section::read<std::vector<std::uint64_t>>(
    std::string_view, const Range*) const;
template std::optional<std::vector<float>> Section::read<std::vector<float>>(std::string_view,
                                                                             const Range*) const;
template std::optional<std::vector<double>> Section::read<std::vector<double>>(std::string_view,
                                                                               const Range*) const;
template std::optional<std::vector<std::string>> Section::read<std::vector<std::string>>(
    std::string_view, const Range*) const;

}  // namespace egomi::config
