// share_dir(): see share_dir.hpp.
#include "services/core/share_dir.hpp"

namespace egomi {

std::filesystem::path share_dir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return std::filesystem::path("share") / "egomi";
  return exe.parent_path().parent_path() / "share" / "egomi";
}

}  // namespace egomi
