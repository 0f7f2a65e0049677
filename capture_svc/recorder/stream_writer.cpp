// StreamWriter: locked, line-complete appends with time-bounded flushing.
#include "capture_svc/recorder/stream_writer.hpp"

namespace egomi::recorder {

StreamWriter::StreamWriter(const std::string& path, const std::string& header,
                           std::shared_ptr<SysIo> io)
    : path_(path), file_(FileWriter::create(path, std::move(io))) {
  file_.append(header);
  file_.flush();
}

bool StreamWriter::append_line(std::string_view line, int64_t now_mono_ns) {
  std::lock_guard lock(mutex_);
  if (!file_.append(line)) return false;
  ++rows_;
  if (oldest_unflushed_mono_ns_ < 0) oldest_unflushed_mono_ns_ = now_mono_ns;
  return true;
}

bool StreamWriter::flush_if_due(int64_t now_mono_ns, int64_t period_ns) {
  std::lock_guard lock(mutex_);
  if (oldest_unflushed_mono_ns_ < 0 || now_mono_ns - oldest_unflushed_mono_ns_ < period_ns) {
    return file_.ok();
  }
  oldest_unflushed_mono_ns_ = -1;
  return file_.flush();
}

bool StreamWriter::finish() {
  std::lock_guard lock(mutex_);
  if (!file_.is_open()) return file_.ok();
  file_.sync();
  return file_.close();
}

uint64_t StreamWriter::rows() const {
  std::lock_guard lock(mutex_);
  return rows_;
}

uint64_t StreamWriter::bytes() const {
  std::lock_guard lock(mutex_);
  return file_.bytes();
}

bool StreamWriter::ok() const {
  std::lock_guard lock(mutex_);
  return file_.ok();
}

std::string StreamWriter::error() const {
  std::lock_guard lock(mutex_);
  return file_.error();
}

}  // namespace egomi::recorder
