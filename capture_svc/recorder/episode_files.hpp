// File-system steps of a raw episode: its name, the next free sequence number in an
// output folder, folder creation, fsync of files and folders, and the final rename from
// `<name>.partial` to `<name>`. Every failure throws RecorderError with path and errno.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "capture_svc/recorder/sys_io.hpp"

namespace egomi::recorder {

inline constexpr const char* kPartialSuffix = ".partial";

// "episode_<YYYYmmddTHHMMSS>Z_<seq, 6 digits>" for a CLOCK_REALTIME time in ns.
std::string episode_name(int64_t utc_ns, uint32_t seq);
// "YYYY-mm-ddTHH:MM:SS.nnnnnnnnnZ".
std::string utc_iso8601(int64_t utc_ns);
// 1 + the largest sequence number of any episode_* entry (complete or partial) in dir,
// 0 when there is none or dir does not exist.
uint32_t next_episode_seq(const std::string& dir);
// mkdir -p (mode 0755).
void make_dirs(const std::string& path);
// Opens path read-only (a file or a folder) and fsyncs it through io.
void fsync_path(const std::string& path, SysIo& io);
// Writes text to path atomically: path.tmp, fsync, rename onto path, fsync of the folder.
void write_file_atomic(const std::string& path, const std::string& text, std::shared_ptr<SysIo> io);
// rename(2) from to to, then fsync of the parent folder.
void rename_and_sync(const std::string& from, const std::string& to, SysIo& io);
// The folder part of a path ("." when it has none).
std::string parent_dir(const std::string& path);

}  // namespace egomi::recorder
