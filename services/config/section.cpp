// Section: structure (child maps, lists of maps), enum choices, the unknown-key check and
// error construction. Typed scalar and list reads are in section_values.cpp.
#include "services/config/section.hpp"

#include <cstdio>
#include <cstdlib>
#include <utility>

#include "services/config/detail/document.hpp"
#include "services/config/detail/map_state.hpp"
#include "services/config/detail/scalar.hpp"
#include "services/config/detail/suggest.hpp"

namespace egomi::config {
namespace {

// "one of 'columns', 'rows'"
std::string one_of_text(const std::vector<std::string>& allowed) {
  std::string text = "one of";
  for (std::size_t i = 0; i < allowed.size(); ++i) {
    text += (i == 0 ? " '" : ", '") + allowed[i] + "'";
  }
  return text;
}

}  // namespace

using detail::MapState;

Section::Section(std::shared_ptr<MapState> state) : state_(std::move(state)) {}

Section Section::from_string(const std::string& yaml_text, const std::string& file_name,
                             const std::string& name) {
  const YAML::Node root = detail::parse_document(yaml_text, file_name);
  const int line = root.IsMap() ? std::max(1, detail::line_of(root)) : 1;
  return Section(detail::make_map_state(file_name, name, root, line, "section"));
}

const std::string& Section::file() const { return state_->file; }
const std::string& Section::path() const { return state_->path; }
int Section::line() const { return state_->line; }

bool Section::has(std::string_view key) const {
  state_->requested.emplace(key);
  return detail::find_entry(state_->node, key).has_value();
}

std::vector<std::string> Section::keys() const {
  std::vector<std::string> names;
  if (state_->node.IsMap()) {
    for (auto it = state_->node.begin(); it != state_->node.end(); ++it) {
      names.push_back(it->first.Scalar());
    }
  }
  return names;
}

Section Section::child(std::string_view key) const {
  if (!has(key)) {
    fail_missing(key, "a map");
  }
  return optional_child(key);
}

Section Section::optional_child(std::string_view key) const {
  MapState& state = *state_;
  state.requested.emplace(key);
  const auto known = state.children.find(key);
  if (known != state.children.end()) {
    return Section(known->second);
  }
  const std::optional<detail::Entry> entry = detail::find_entry(state.node, key);
  const YAML::Node value = entry ? entry->value : YAML::Node();
  const int line = entry ? detail::line_of(entry->key) : 0;
  auto child_state =
      detail::make_map_state(state.file, detail::join_key(state.path, key), value, line, "key");
  if (entry) {
    state.consumed.emplace(key);
  }
  state.children.emplace(std::string(key), child_state);
  return Section(std::move(child_state));
}

std::vector<Section> Section::children(std::string_view key) const {
  return read_children(key, true);
}

std::vector<Section> Section::optional_children(std::string_view key) const {
  return read_children(key, false);
}

std::vector<Section> Section::read_children(std::string_view key, bool required) const {
  MapState& state = *state_;
  state.requested.emplace(key);
  const std::optional<detail::Entry> entry = detail::find_entry(state.node, key);
  if (!entry) {
    if (required) {
      fail_missing(key, "a list of maps");
    }
    return {};
  }
  state.consumed.emplace(key);
  const std::string path = detail::join_key(state.path, key);
  const YAML::Node& list = entry->value;
  if (!list.IsNull() && !list.IsSequence()) {
    fail(key, "expected a list of maps, found " + detail::describe(list));
  }
  auto& elements = state.lists[std::string(key)];
  if (elements.empty()) {
    for (std::size_t i = 0; list.IsSequence() && i < list.size(); ++i) {
      const YAML::Node element = list[i];
      elements.push_back(detail::make_map_state(state.file, detail::index_key(path, i), element,
                                                detail::line_of(element), "key"));
    }
  }
  std::vector<Section> sections;
  for (const std::shared_ptr<MapState>& element : elements) {
    sections.push_back(Section(element));
  }
  return sections;
}

std::string Section::require_one_of(std::string_view key,
                                    const std::vector<std::string>& allowed) const {
  std::optional<std::string> value = read_choice(key, allowed);
  if (!value) {
    fail_missing(key, one_of_text(allowed));
  }
  return *std::move(value);
}

std::string Section::one_of(std::string_view key, const std::vector<std::string>& allowed,
                            std::string_view default_value) const {
  if (std::find(allowed.begin(), allowed.end(), default_value) == allowed.end()) {
    std::fprintf(stderr, "egomi::config: default '%.*s' of key '%s' is not among the allowed\n",
                 static_cast<int>(default_value.size()), default_value.data(),
                 detail::join_key(path(), key).c_str());
    std::abort();
  }
  std::optional<std::string> value = read_choice(key, allowed);
  return value ? *std::move(value) : std::string(default_value);
}

std::optional<std::string> Section::read_choice(std::string_view key,
                                                const std::vector<std::string>& allowed) const {
  MapState& state = *state_;
  state.requested.emplace(key);
  const std::optional<detail::Entry> entry = detail::find_entry(state.node, key);
  if (!entry) {
    return std::nullopt;
  }
  state.consumed.emplace(key);
  const YAML::Node& value = entry->value;
  const bool is_string = value.IsScalar() && detail::classify(value) == detail::ScalarKind::kString;
  if (is_string && std::find(allowed.begin(), allowed.end(), value.Scalar()) != allowed.end()) {
    return value.Scalar();
  }
  std::string message = "expected " + one_of_text(allowed) + ", found " + detail::describe(value);
  if (is_string) {
    message += detail::did_you_mean(value.Scalar(), allowed);
  }
  fail(key, message);
}

void Section::finish() const {
  std::vector<ConfigIssue> issues;
  detail::collect_unknown_keys(*state_, issues);
  detail::throw_if_any(std::move(issues));
}

void Section::fail(std::string_view key, const std::string& message) const {
  const std::optional<detail::Entry> entry = detail::find_entry(state_->node, key);
  const std::string path = detail::join_key(state_->path, key);
  const int line = entry ? detail::line_of(entry->key) : state_->line;
  throw ConfigError(ConfigIssue{state_->file, path, line, "key '" + path + "': " + message});
}

void Section::fail_missing(std::string_view key, const std::string& expected) const {
  const std::string path = detail::join_key(state_->path, key);
  std::string message = "key '" + path + "' is missing (expected " + expected + ")";
  if (state_->line > 0) {
    message += " in section starting at line " + std::to_string(state_->line);
  } else {
    message += "; section '" + state_->path + "' is absent";
  }
  throw ConfigError(ConfigIssue{state_->file, path, state_->line, message});
}

}  // namespace egomi::config
