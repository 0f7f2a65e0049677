// The page's static files: maps a request target to a file under the web root, refusing
// anything that could leave it, and names its Content-Type. Pure path logic plus one read;
// thread-safe.
//
//   "/" or "/?..."          -> index.html
//   "/vr.js", "/a/b.css"    -> that file, when every segment is a plain name
//   "..", ".", "//", "\", NUL, %-escapes, hidden names (".git") -> refused (404)
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace egomi::capture {

class StaticFiles {
 public:
  /// root: the directory holding index.html and the scripts (need not exist yet).
  explicit StaticFiles(std::filesystem::path root);

  /// The file a request target names, or nullopt when the target is refused. The query
  /// string is ignored. Does not touch the filesystem.
  std::optional<std::filesystem::path> resolve(std::string_view target) const;

  /// The file's bytes, or nullopt when it does not exist, is not a regular file or cannot
  /// be read (a symlink is followed only when it stays under the root).
  std::optional<std::string> read(const std::filesystem::path& file) const;

  /// "text/html; charset=utf-8", "text/javascript; charset=utf-8", ...; by extension.
  static std::string_view content_type(const std::filesystem::path& file);

  const std::filesystem::path& root() const { return root_; }

 private:
  std::filesystem::path root_;
};

}  // namespace egomi::capture
