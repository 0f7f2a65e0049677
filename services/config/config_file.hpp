// ConfigFile: one YAML config file, a map whose top-level keys are sections: `common`
// (shared by every service) and one section per service instance (`ik_svc`, ...). A
// service opens its own section and `common`, reads them through Section, then calls
// finish() so that any key nothing read fails start-up.
//
//   auto file = ConfigFile::load(path);
//   file.check_sections({"common", "ik_svc", "arm_driver"});
//   const Section ik = file.section("ik_svc");
//   const double rate_hz = ik.require<double>("rate_hz", Range::positive());
//   file.finish();
//
// Copies share one file and its tracking. Start-up only, one thread. Every failure is a
// ConfigError naming the file (and line where there is one).
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "services/config/section.hpp"

namespace egomi::config {

class ConfigFile {
 public:
  // Reads and parses path. ConfigError if it cannot be read (with the errno text), on a
  // YAML syntax error (line and column), on duplicate or non-scalar keys, or when the top
  // level is not a map. An empty file is a file without sections.
  static ConfigFile load(const std::filesystem::path& path);
  // The same from text; file_name stands in for the path in messages.
  static ConfigFile from_string(const std::string& yaml_text, const std::string& file_name);

  const std::string& file() const;
  // Top-level keys, in file order.
  std::vector<std::string> section_names() const;

  // ConfigError listing every top-level key not in known, each with a suggestion
  // ("unknown section 'ik_scv' (did you mean 'ik_svc'?)"). known must name `common` too.
  void check_sections(const std::vector<std::string>& known) const;

  // The section called name; ConfigError if absent. Opening a section twice returns the
  // same tracking.
  Section section(std::string_view name) const;
  // The same, but an absent section reads as empty so that all defaults apply.
  Section optional_section(std::string_view name) const;

  // Section::finish() over every section opened so far, reporting all unknown keys of all
  // of them in one ConfigError. Sections never opened (other services') are not checked.
  void finish() const;

 private:
  explicit ConfigFile(Section root);

  Section root_;
};

}  // namespace egomi::config
