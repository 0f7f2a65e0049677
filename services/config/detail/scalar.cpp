// Internal: YAML 1.2 core-schema scalar resolution and node descriptions.
#include "services/config/detail/scalar.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

namespace egomi::config::detail {
namespace {

constexpr std::size_t kMaxShownChars = 40;

bool all_of_digits(std::string_view text, std::string_view digits) {
  return !text.empty() && text.find_first_not_of(digits) == std::string_view::npos;
}

constexpr std::string_view kDecimal = "0123456789";
constexpr std::string_view kOctal = "01234567";
constexpr std::string_view kHex = "0123456789abcdefABCDEF";

std::string_view strip_plus(std::string_view text) {
  return !text.empty() && text.front() == '+' ? text.substr(1) : text;
}

bool is_int_text(std::string_view text) {
  if (text.starts_with("0x")) {
    return all_of_digits(text.substr(2), kHex);
  }
  if (text.starts_with("0o")) {
    return all_of_digits(text.substr(2), kOctal);
  }
  if (!text.empty() && (text.front() == '-' || text.front() == '+')) {
    text.remove_prefix(1);
  }
  return all_of_digits(text, kDecimal);
}

bool is_special_float(std::string_view text) {
  text = strip_plus(text);
  if (!text.empty() && text.front() == '-') {
    text.remove_prefix(1);
  }
  return text == ".inf" || text == ".Inf" || text == ".INF";
}

bool is_nan_text(std::string_view text) {
  return text == ".nan" || text == ".NaN" || text == ".NAN";
}

// [-+]? ( \. [0-9]+ | [0-9]+ ( \. [0-9]* )? ) ( [eE] [-+]? [0-9]+ )?
bool is_float_text(std::string_view text) {
  if (is_special_float(text) || is_nan_text(text)) {
    return true;
  }
  if (!text.empty() && (text.front() == '-' || text.front() == '+')) {
    text.remove_prefix(1);
  }
  const std::size_t exponent = text.find_first_of("eE");
  std::string_view mantissa = text.substr(0, exponent);
  if (exponent != std::string_view::npos) {
    std::string_view power = text.substr(exponent + 1);
    if (!power.empty() && (power.front() == '-' || power.front() == '+')) {
      power.remove_prefix(1);
    }
    if (!all_of_digits(power, kDecimal)) {
      return false;
    }
  }
  const std::size_t dot = mantissa.find('.');
  const std::string_view whole = mantissa.substr(0, dot);
  const std::string_view fraction =
      dot == std::string_view::npos ? std::string_view() : mantissa.substr(dot + 1);
  const bool whole_ok = whole.empty() || all_of_digits(whole, kDecimal);
  const bool fraction_ok = fraction.empty() || all_of_digits(fraction, kDecimal);
  return whole_ok && fraction_ok && (!whole.empty() || !fraction.empty());
}

template <typename Int>
std::optional<Int> parse_integer(std::string_view text) {
  int base = 10;
  if (text.starts_with("0x") || text.starts_with("0o")) {
    base = text[1] == 'x' ? 16 : 8;
    text.remove_prefix(2);
  }
  text = strip_plus(text);
  Int value{};
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value, base);
  if (result.ec != std::errc() || result.ptr != text.data() + text.size()) {
    return std::nullopt;
  }
  return value;
}

std::string shown(std::string_view text) {
  if (text.size() <= kMaxShownChars) {
    return std::string(text);
  }
  return std::string(text.substr(0, kMaxShownChars)) + "...";
}

}  // namespace

ScalarKind classify(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) {
    return ScalarKind::kNull;
  }
  const std::string& tag = node.Tag();
  if (tag == "!" || tag == "tag:yaml.org,2002:str") {
    return ScalarKind::kString;
  }
  return classify_plain(node.Scalar());
}

ScalarKind classify_plain(std::string_view text) {
  if (text.empty() || text == "~" || text == "null" || text == "Null" || text == "NULL") {
    return ScalarKind::kNull;
  }
  if (text == "true" || text == "True" || text == "TRUE" || text == "false" || text == "False" ||
      text == "FALSE") {
    return ScalarKind::kBool;
  }
  if (is_int_text(text)) {
    return ScalarKind::kInt;
  }
  if (is_float_text(text)) {
    return ScalarKind::kFloat;
  }
  return ScalarKind::kString;
}

bool parse_bool(std::string_view text) { return text.front() == 't' || text.front() == 'T'; }

std::optional<std::int64_t> parse_int64(std::string_view text) {
  return parse_integer<std::int64_t>(text);
}

std::optional<std::uint64_t> parse_uint64(std::string_view text) {
  if (text.starts_with('-')) {
    return std::nullopt;
  }
  return parse_integer<std::uint64_t>(text);
}

std::optional<double> parse_float(std::string_view text) {
  if (is_nan_text(text)) {
    return std::nan("");
  }
  if (is_special_float(text)) {
    const double inf = std::numeric_limits<double>::infinity();
    return text.find('-') == std::string_view::npos ? inf : -inf;
  }
  if (text.starts_with("0x") || text.starts_with("0o")) {
    const std::optional<std::uint64_t> integer = parse_uint64(text);
    return integer ? std::optional<double>(static_cast<double>(*integer)) : std::nullopt;
  }
  text = strip_plus(text);
  double value = 0.0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (result.ec != std::errc() || result.ptr != text.data() + text.size()) {
    return std::nullopt;
  }
  return value;
}

std::string describe(const YAML::Node& node) {
  if (node.IsMap()) {
    return "a map";
  }
  if (node.IsSequence()) {
    return "a list";
  }
  switch (classify(node)) {
    case ScalarKind::kNull:
      return "null";
    case ScalarKind::kBool:
      return "bool '" + node.Scalar() + "'";
    case ScalarKind::kInt:
      return "int '" + node.Scalar() + "'";
    case ScalarKind::kFloat:
      return "float '" + node.Scalar() + "'";
    case ScalarKind::kString:
      break;
  }
  return "string '" + shown(node.Scalar()) + "'";
}

int line_of(const YAML::Node& node) {
  if (!node.IsDefined()) {
    return 0;
  }
  const int line = node.Mark().line;
  return line >= 0 ? line + 1 : 0;
}

}  // namespace egomi::config::detail
