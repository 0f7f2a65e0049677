// Test helpers for egomi_config: catching the ConfigError of a call, and a temporary
// directory that removes itself.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <utility>

#include "services/config/config.hpp"

namespace egomi::config::testing {

// Runs f and returns the ConfigError it throws; a test failure if it throws none.
template <typename F>
ConfigError error_of(F&& f) {
  try {
    std::forward<F>(f)();
  } catch (const ConfigError& error) {
    return error;
  }
  ADD_FAILURE() << "expected a ConfigError";
  return ConfigError(ConfigIssue{"<none>", "", 0, "no error"});
}

// A fresh directory under the system temporary directory, removed with its contents.
class TempDir {
 public:
  TempDir() {
    std::random_device seed_source;
    const auto ticks = std::chrono::steady_clock::now().time_since_epoch().count();
    path_ = std::filesystem::temp_directory_path() /
            ("egomi_config_test_" + std::to_string(ticks) + "_" + std::to_string(seed_source()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }

  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const std::filesystem::path file = path_ / name;
    std::ofstream(file) << text;
    return file;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace egomi::config::testing
