// File-system steps of a raw episode.
#include "capture_svc/recorder/episode_files.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <ctime>

#include "capture_svc/recorder/file_writer.hpp"
#include "capture_svc/recorder/recorder_error.hpp"

namespace egomi::recorder {
namespace {

std::tm utc_tm(int64_t utc_ns) {
  const std::time_t secs = static_cast<std::time_t>(utc_ns / 1'000'000'000);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  return tm;
}

}  // namespace

std::string episode_name(int64_t utc_ns, uint32_t seq) {
  const std::tm tm = utc_tm(utc_ns);
  char buf[64];
  std::snprintf(buf, sizeof buf, "episode_%04d%02d%02dT%02d%02d%02dZ_%06u", tm.tm_year + 1900, tm.tm_mon + 1,
                tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, seq);
  return buf;
}

std::string utc_iso8601(int64_t utc_ns) {
  const std::tm tm = utc_tm(utc_ns);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%09lldZ", tm.tm_year + 1900, tm.tm_mon + 1,
                tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec,
                static_cast<long long>(utc_ns % 1'000'000'000));
  return buf;
}

uint32_t next_episode_seq(const std::string& dir) {
  DIR* d = ::opendir(dir.c_str());
  if (d == nullptr) {
    if (errno == ENOENT) return 0;
    throw RecorderError(errno_message("opendir", dir, errno));
  }
  uint32_t next = 0;
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name.rfind("episode_", 0) != 0) continue;
    // episode_<time>Z_<seq>[.partial]
    const auto z = name.find("Z_");
    if (z == std::string::npos) continue;
    uint32_t seq = 0;
    const char* first = name.data() + z + 2;
    const auto r = std::from_chars(first, name.data() + name.size(), seq);
    if (r.ec == std::errc() && r.ptr != first && seq + 1 > next) next = seq + 1;
  }
  ::closedir(d);
  return next;
}

void make_dirs(const std::string& path) {
  std::string prefix;
  std::size_t pos = 0;
  while (pos != std::string::npos) {
    pos = path.find('/', pos + 1);
    prefix = path.substr(0, pos);
    if (prefix.empty()) continue;
    if (::mkdir(prefix.c_str(), 0755) != 0 && errno != EEXIST) {
      throw RecorderError(errno_message("mkdir", prefix, errno));
    }
  }
}

void fsync_path(const std::string& path, SysIo& io) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw RecorderError(errno_message("open for fsync", path, errno));
  const int r = io.fsync(fd);
  const int err = errno;
  ::close(fd);
  if (r != 0) throw RecorderError(errno_message("fsync", path, err));
}

void write_file_atomic(const std::string& path, const std::string& text, std::shared_ptr<SysIo> io) {
  if (!io) io = SysIo::system();
  const std::string tmp = path + ".tmp";
  SysIo& sys = *io;
  FileWriter w = FileWriter::create(tmp, std::move(io));
  w.append(text);
  w.sync();
  w.close();
  if (!w.ok()) throw RecorderError(w.error());
  rename_and_sync(tmp, path, sys);
}

void rename_and_sync(const std::string& from, const std::string& to, SysIo& io) {
  if (::rename(from.c_str(), to.c_str()) != 0) {
    throw RecorderError(errno_message("rename to '" + to + "' of", from, errno));
  }
  fsync_path(parent_dir(to), io);
}

std::string parent_dir(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

}  // namespace egomi::recorder
