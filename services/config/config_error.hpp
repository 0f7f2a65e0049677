// ConfigError: the single exception type for bad configuration. Thrown at start-up only,
// it names the file, the full dotted key path (e.g. "ik_svc.body.rate_hz", list elements as
// "ik_svc.arms[1].name"), the 1-based line (0 when no line applies, e.g. a missing file) and
// a message holding the expected and the found value. One error may carry several issues
// (all unknown keys of a file are reported at once); what() lists every issue, one a line,
// as "file:line: message", and the accessors describe the first.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace egomi::config {

// One problem found in a config file.
struct ConfigIssue {
  std::string file;     // path as given to the loader, or the pseudo file name
  std::string key;      // full dotted key path; empty for file-level problems
  int line = 0;         // 1-based; 0 when unknown or not applicable
  std::string message;  // the text after "file:line: "
};

// "file:line: message", or "file: message" when line is 0.
std::string format_issue(const ConfigIssue& issue);

class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(ConfigIssue issue);
  // issues must not be empty (aborts otherwise: a programming error).
  explicit ConfigError(std::vector<ConfigIssue> issues);

  const std::string& file() const noexcept { return first().file; }
  const std::string& key() const noexcept { return first().key; }
  int line() const noexcept { return first().line; }
  const std::string& message() const noexcept { return first().message; }
  const std::vector<ConfigIssue>& issues() const noexcept { return *issues_; }

 private:
  const ConfigIssue& first() const noexcept { return issues_->front(); }

  // Shared so that copying the exception cannot throw.
  std::shared_ptr<const std::vector<ConfigIssue>> issues_;
};

}  // namespace egomi::config
