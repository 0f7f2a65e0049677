// Internal (not public API): turns YAML text into a checked document. Rejects, as
// ConfigError naming file and line: syntax errors (with the column), more than one YAML
// document, and map keys that are not plain scalars, are null, or repeat (yaml-cpp keeps
// duplicates silently, so a repeated key would otherwise shadow the other).
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

namespace egomi::config::detail {

// Returns the root node: a null node for an empty document, otherwise whatever the text
// holds (the caller checks that it is a map).
YAML::Node parse_document(const std::string& text, const std::string& file);

}  // namespace egomi::config::detail
