// Internal (not public API): resolves YAML scalars by the YAML 1.2 core schema and
// describes any node for error messages. Quoted scalars and `!!str` are always strings;
// plain scalars are null (~, null, empty), bool (true/false in three casings), int
// (decimal, 0x hex, 0o octal), float (decimal, exponent, .inf, .nan) or else strings.
// yaml-cpp itself does not distinguish these, so the rules live here.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace egomi::config::detail {

enum class ScalarKind { kNull, kBool, kInt, kFloat, kString };

// node is a scalar or null; maps and lists are the caller's business.
ScalarKind classify(const YAML::Node& node);
// The kind text would have as a plain (unquoted) scalar.
ScalarKind classify_plain(std::string_view text);

// Preconditions: text classified as kBool / kInt / kInt or kFloat respectively.
bool parse_bool(std::string_view text);
std::optional<std::int64_t> parse_int64(std::string_view text);    // nullopt: out of range
std::optional<std::uint64_t> parse_uint64(std::string_view text);  // nullopt: negative or too big
std::optional<double> parse_float(std::string_view text);          // nullopt: out of range

// "string 'fast'", "int '3'", "float '2.5'", "bool 'true'", "null", "a map", "a list".
std::string describe(const YAML::Node& node);

// 1-based line of a parsed node; 0 when yaml-cpp has no mark for it.
int line_of(const YAML::Node& node);

}  // namespace egomi::config::detail
