// Where the project's shipped data files are: <executable's dir>/../share/egomi, the same in
// the build tree (build/bin, build/share/egomi) and after install (bin/, share/egomi/).
#pragma once

#include <filesystem>

namespace egomi {

// The share/egomi folder beside this executable's bin folder; "share/egomi" (relative to the
// working directory) when /proc/self/exe cannot be read.
std::filesystem::path share_dir();

}  // namespace egomi
