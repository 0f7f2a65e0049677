// ConfigFile: reading the file, the section-name check and the whole-file finish().
#include "services/config/config_file.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <system_error>
#include <utility>

#include "services/config/detail/document.hpp"
#include "services/config/detail/map_state.hpp"
#include "services/config/detail/scalar.hpp"
#include "services/config/detail/suggest.hpp"

namespace egomi::config {
namespace {

struct FileCloser {
  void operator()(std::FILE* file) const { std::fclose(file); }
};

[[noreturn]] void fail_io(const std::string& file, std::string_view action, int error) {
  throw ConfigError(ConfigIssue{file, "", 0,
                                "cannot " + std::string(action) +
                                    " config file: " + std::generic_category().message(error) +
                                    " (errno " + std::to_string(error) + ")"});
}

std::string read_text(const std::string& file) {
  errno = 0;
  const std::unique_ptr<std::FILE, FileCloser> stream(std::fopen(file.c_str(), "rb"));
  if (!stream) {
    fail_io(file, "open", errno);
  }
  std::string text;
  char buffer[4096];
  std::size_t count = 0;
  while ((count = std::fread(buffer, 1, sizeof buffer, stream.get())) > 0) {
    text.append(buffer, count);
  }
  if (std::ferror(stream.get()) != 0) {
    fail_io(file, "read", errno);
  }
  return text;
}

}  // namespace

ConfigFile::ConfigFile(Section root) : root_(std::move(root)) {}

ConfigFile ConfigFile::load(const std::filesystem::path& path) {
  const std::string file = path.string();
  return from_string(read_text(file), file);
}

ConfigFile ConfigFile::from_string(const std::string& yaml_text, const std::string& file_name) {
  const YAML::Node root = detail::parse_document(yaml_text, file_name);
  if (root.IsDefined() && !root.IsNull() && !root.IsMap()) {
    throw ConfigError(ConfigIssue{
        file_name, "", detail::line_of(root),
        "expected a map of sections at the top level, found " + detail::describe(root)});
  }
  return ConfigFile(Section(detail::make_map_state(file_name, "", root, 1, "section")));
}

const std::string& ConfigFile::file() const { return root_.file(); }

std::vector<std::string> ConfigFile::section_names() const { return root_.keys(); }

void ConfigFile::check_sections(const std::vector<std::string>& known) const {
  std::vector<ConfigIssue> issues;
  const YAML::Node& root = root_.state_->node;
  for (auto it = root.begin(); root.IsMap() && it != root.end(); ++it) {
    const std::string& name = it->first.Scalar();
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      issues.push_back(
          ConfigIssue{file(), name, detail::line_of(it->first),
                      "unknown section '" + name + "'" + detail::did_you_mean(name, known)});
    }
  }
  detail::throw_if_any(std::move(issues));
}

Section ConfigFile::section(std::string_view name) const {
  if (!root_.has(name)) {
    throw ConfigError(ConfigIssue{file(), std::string(name), 0,
                                  "section '" + std::string(name) + "' is missing" +
                                      detail::did_you_mean(name, section_names())});
  }
  return root_.optional_child(name);
}

Section ConfigFile::optional_section(std::string_view name) const {
  return root_.optional_child(name);
}

void ConfigFile::finish() const {
  std::vector<ConfigIssue> issues;
  for (const auto& [name, state] : root_.state_->children) {
    detail::collect_unknown_keys(*state, issues);
  }
  detail::throw_if_any(std::move(issues));
}

}  // namespace egomi::config
