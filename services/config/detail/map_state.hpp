// Internal (not public API): the shared, mutable tracking state behind a Section. Each map
// read through a Section has one MapState recording the keys asked for (for suggestions)
// and the keys actually read (consumed); child maps and list elements opened through it
// are kept so that the unknown-key check can walk the whole subtree. Start-up only, one
// thread.
#pragma once

#include <yaml-cpp/yaml.h>

#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "services/config/config_error.hpp"

namespace egomi::config::detail {

struct MapState {
  std::string file;
  std::string path;  // full dotted path of this map; empty for a document root
  YAML::Node node;   // a map, or null for an empty/absent section
  int line = 0;      // 1-based line where the map starts; 0 when absent
  std::set<std::string, std::less<>> requested;
  std::set<std::string, std::less<>> consumed;
  std::map<std::string, std::shared_ptr<MapState>, std::less<>> children;
  std::map<std::string, std::vector<std::shared_ptr<MapState>>, std::less<>> lists;
};

struct Entry {
  YAML::Node key;
  YAML::Node value;
};

std::optional<Entry> find_entry(const YAML::Node& map, std::string_view key);

std::string join_key(std::string_view path, std::string_view key);  // "a.b"
std::string index_key(std::string_view path, std::size_t index);    // "a.b[2]"

// State for a value that must be a map; null reads as an empty map. Otherwise throws
// ConfigError "<label> '<path>': expected a map, found ..." ("the top level: ..." for a root).
std::shared_ptr<MapState> make_map_state(const std::string& file, std::string path,
                                         const YAML::Node& value, int line, std::string_view label);

// Appends one issue per key, anywhere under state, that was never read.
void collect_unknown_keys(const MapState& state, std::vector<ConfigIssue>& out);

// Throws one ConfigError holding every issue, sorted by line; does nothing if empty.
void throw_if_any(std::vector<ConfigIssue> issues);

}  // namespace egomi::config::detail
