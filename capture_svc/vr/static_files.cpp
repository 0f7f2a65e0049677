// The page's static files: see static_files.hpp.
#include "capture_svc/vr/static_files.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

namespace egomi::capture {
namespace {

bool plain_segment(std::string_view s) {
  if (s.empty() || s.front() == '.') return false;
  for (const char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
                    c == '_' || c == '.';
    if (!ok) return false;
  }
  return true;
}

}  // namespace

StaticFiles::StaticFiles(std::filesystem::path root) : root_(std::move(root)) {}

std::optional<std::filesystem::path> StaticFiles::resolve(std::string_view target) const {
  const std::size_t query = target.find_first_of("?#");
  if (query != std::string_view::npos) target = target.substr(0, query);
  if (target.empty() || target.front() != '/') return std::nullopt;
  if (target == "/") return root_ / "index.html";
  std::filesystem::path out = root_;
  std::string_view rest = target.substr(1);
  while (!rest.empty()) {
    const std::size_t slash = rest.find('/');
    const std::string_view segment = rest.substr(0, slash);
    if (!plain_segment(segment)) return std::nullopt;
    out /= std::string(segment);
    if (slash == std::string_view::npos) break;
    rest = rest.substr(slash + 1);
    if (rest.empty()) return std::nullopt;  // a trailing slash names a directory
  }
  return out;
}

std::optional<std::string> StaticFiles::read(const std::filesystem::path& file) const {
  std::error_code ec;
  const auto canonical_root = std::filesystem::canonical(root_, ec);
  if (ec) return std::nullopt;
  const auto canonical_file = std::filesystem::canonical(file, ec);
  if (ec || !std::filesystem::is_regular_file(canonical_file, ec)) return std::nullopt;
  const auto [root_end, file_it] = std::mismatch(canonical_root.begin(), canonical_root.end(),
                                                 canonical_file.begin(), canonical_file.end());
  if (root_end != canonical_root.end()) return std::nullopt;  // a symlink out of the root
  std::ifstream in(canonical_file, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string_view StaticFiles::content_type(const std::filesystem::path& file) {
  const std::string ext = file.extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  if (ext == ".ico") return "image/x-icon";
  if (ext == ".txt" || ext == ".md") return "text/plain; charset=utf-8";
  return "application/octet-stream";
}

}  // namespace egomi::capture
