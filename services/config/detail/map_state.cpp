// Internal: key lookup, map-state creation and the unknown-key walk.
#include "services/config/detail/map_state.hpp"

#include <algorithm>

#include "services/config/detail/scalar.hpp"
#include "services/config/detail/suggest.hpp"

namespace egomi::config::detail {

std::optional<Entry> find_entry(const YAML::Node& map, std::string_view key) {
  if (!map.IsMap()) {
    return std::nullopt;
  }
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == key) {
      return Entry{it->first, it->second};
    }
  }
  return std::nullopt;
}

std::string join_key(std::string_view path, std::string_view key) {
  if (path.empty()) {
    return std::string(key);
  }
  return std::string(path) + '.' + std::string(key);
}

std::string index_key(std::string_view path, std::size_t index) {
  return std::string(path) + '[' + std::to_string(index) + ']';
}

std::shared_ptr<MapState> make_map_state(const std::string& file, std::string path,
                                         const YAML::Node& value, int line,
                                         std::string_view label) {
  if (value.IsDefined() && !value.IsNull() && !value.IsMap()) {
    const std::string what =
        path.empty() ? "the top level" : std::string(label) + " '" + path + "'";
    throw ConfigError(
        ConfigIssue{file, path, line, what + ": expected a map, found " + describe(value)});
  }
  auto state = std::make_shared<MapState>();
  state->file = file;
  state->path = std::move(path);
  state->node = value.IsMap() ? value : YAML::Node();
  state->line = line;
  return state;
}

void collect_unknown_keys(const MapState& state, std::vector<ConfigIssue>& out) {
  if (state.node.IsMap()) {
    const std::vector<std::string> known(state.requested.begin(), state.requested.end());
    for (auto it = state.node.begin(); it != state.node.end(); ++it) {
      const std::string& key = it->first.Scalar();
      if (state.consumed.contains(key)) {
        continue;
      }
      const std::string path = join_key(state.path, key);
      out.push_back(ConfigIssue{state.file, path, line_of(it->first),
                                "unknown key '" + path + "'" + did_you_mean(key, known)});
    }
  }
  for (const auto& [key, child] : state.children) {
    collect_unknown_keys(*child, out);
  }
  for (const auto& [key, elements] : state.lists) {
    for (const std::shared_ptr<MapState>& element : elements) {
      collect_unknown_keys(*element, out);
    }
  }
}

void throw_if_any(std::vector<ConfigIssue> issues) {
  if (issues.empty()) {
    return;
  }
  std::stable_sort(issues.begin(), issues.end(),
                   [](const ConfigIssue& a, const ConfigIssue& b) { return a.line < b.line; });
  throw ConfigError(std::move(issues));
}

}  // namespace egomi::config::detail
