// Durable file operations of the dataset writer: whole files replaced atomically (temporary
// name, fsync, rename, fsync of the folder), folders renamed durably, videos hard-linked
// (or copied across file systems) into place, JSON read back. Each returns an empty string
// on success or the error with path and errno text.
//
// Threading: pure functions over the file system.
#pragma once

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace egomi::convert {

std::string write_file_atomic(const std::string& path, const std::string& content);
std::string rename_synced(const std::string& from, const std::string& to);
std::string link_or_copy(const std::string& from, const std::string& to);
// fsync of a file or folder.
std::string sync_path(const std::string& path);
// nullopt when missing or not JSON.
std::optional<nlohmann::json> read_json_file(const std::string& path);

}  // namespace egomi::convert
