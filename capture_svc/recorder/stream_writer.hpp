// StreamWriter: one append-only, line-oriented stream file of an episode (streams/*.csv,
// cameras/*.frames.csv): a header line, then one complete line per sample. Lines reach the
// kernel whole, at the latest flush_period_s after they were added (flush_if_due from the
// recorder's flusher thread), so a crash loses at most that much of the stream.
//
// Threading: every method takes the writer's own lock; any thread.
#pragma once

#include <cstdint>
#include <mutex>
#include <string>
#include <string_view>

#include "capture_svc/recorder/file_writer.hpp"

namespace egomi::recorder {

class StreamWriter {
 public:
  // Creates the file and writes the header. Throws RecorderError when open(2) fails.
  StreamWriter(const std::string& path, const std::string& header, std::shared_ptr<SysIo> io);

  // Appends one line (ending in '\n'). False when the file has failed (see error()).
  bool append_line(std::string_view line, int64_t now_mono_ns);
  // Hands buffered lines to the kernel when the oldest is older than period_ns.
  bool flush_if_due(int64_t now_mono_ns, int64_t period_ns);
  // flush + fsync + close. False (with error()) on failure.
  bool finish();

  uint64_t rows() const;
  uint64_t bytes() const;
  bool ok() const;
  std::string error() const;
  const std::string& path() const { return path_; }

 private:
  const std::string path_;
  mutable std::mutex mutex_;
  FileWriter file_;
  uint64_t rows_ = 0;
  int64_t oldest_unflushed_mono_ns_ = -1;
};

}  // namespace egomi::recorder
