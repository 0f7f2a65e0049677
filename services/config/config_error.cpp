// ConfigError: message formatting for configuration issues.
#include "services/config/config_error.hpp"

#include <cstdio>
#include <cstdlib>
#include <utility>

namespace egomi::config {
namespace {

std::string format_all(const std::vector<ConfigIssue>& issues) {
  if (issues.empty()) {
    std::fputs("egomi::config::ConfigError built without any issue\n", stderr);
    std::abort();
  }
  std::string text;
  for (const ConfigIssue& issue : issues) {
    if (!text.empty()) {
      text += '\n';
    }
    text += format_issue(issue);
  }
  return text;
}

}  // namespace

std::string format_issue(const ConfigIssue& issue) {
  std::string text = issue.file;
  if (issue.line > 0) {
    text += ':' + std::to_string(issue.line);
  }
  return text + ": " + issue.message;
}

ConfigError::ConfigError(ConfigIssue issue)
    : ConfigError(std::vector<ConfigIssue>{std::move(issue)}) {}

ConfigError::ConfigError(std::vector<ConfigIssue> issues)
    : std::runtime_error(format_all(issues)),
      issues_(std::make_shared<const std::vector<ConfigIssue>>(std::move(issues))) {}

}  // namespace egomi::config
