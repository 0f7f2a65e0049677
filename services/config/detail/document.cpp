// Internal: YAML parsing with syntax-error conversion and key checks.
#include "services/config/detail/document.hpp"

#include <map>
#include <vector>

#include "services/config/config_error.hpp"
#include "services/config/detail/map_state.hpp"
#include "services/config/detail/scalar.hpp"

namespace egomi::config::detail {
namespace {

void check_keys(const YAML::Node& node, const std::string& path, const std::string& file,
                std::vector<ConfigIssue>& out) {
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      check_keys(node[i], index_key(path, i), file, out);
    }
    return;
  }
  if (!node.IsMap()) {
    return;
  }
  std::map<std::string, int> first_line;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const int line = line_of(it->first);
    if (!it->first.IsScalar() || classify(it->first) == ScalarKind::kNull) {
      const std::string where = path.empty() ? std::string("the top level") : "'" + path + "'";
      out.push_back(
          ConfigIssue{file, path, line,
                      "a key in " + where + " must be a plain name, found " + describe(it->first)});
      continue;
    }
    const std::string key = join_key(path, it->first.Scalar());
    const auto [previous, inserted] = first_line.emplace(it->first.Scalar(), line);
    if (!inserted) {
      out.push_back(ConfigIssue{
          file, key, line,
          "duplicate key '" + key + "' (first at line " + std::to_string(previous->second) + ")"});
    }
    check_keys(it->second, key, file, out);
  }
}

}  // namespace

YAML::Node parse_document(const std::string& text, const std::string& file) {
  std::vector<YAML::Node> documents;
  try {
    documents = YAML::LoadAll(text);
  } catch (const YAML::Exception& error) {
    throw ConfigError(ConfigIssue{
        file, "", error.mark.line + 1,
        "YAML syntax error at column " + std::to_string(error.mark.column + 1) + ": " + error.msg});
  }
  if (documents.size() > 1) {
    throw ConfigError(ConfigIssue{file, "", line_of(documents[1]),
                                  "holds " + std::to_string(documents.size()) +
                                      " YAML documents; a config file holds exactly one"});
  }
  if (documents.empty()) {
    return YAML::Node();
  }
  std::vector<ConfigIssue> issues;
  check_keys(documents.front(), "", file, issues);
  throw_if_any(std::move(issues));
  return documents.front();
}

}  // namespace egomi::config::detail
