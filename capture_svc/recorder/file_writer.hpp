// FileWriter: an append-only file with a user-space buffer, written through a SysIo seam.
//
// Bytes handed to one append() reach the kernel in one piece and never split across two
// write(2) calls unless they exceed the buffer, so a stream that appends whole lines is
// line-complete after a kill -9 (the kernel keeps what write(2) accepted). The first failed
// system call (ENOSPC, EIO, ...) makes the writer failed for good: later calls do nothing
// and return false, and error() names the file and the errno text. Never throws after
// create().
//
// Threading: not synchronised; one thread at a time (callers hold their own lock).
// Move-only; a moved-from writer owns no descriptor.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "capture_svc/recorder/sys_io.hpp"

namespace egomi::recorder {

class FileWriter {
 public:
  static constexpr std::size_t kDefaultBufferBytes = 64 * 1024;

  FileWriter() = default;
  // Creates (or truncates) path. Throws RecorderError with errno text when open(2) fails.
  static FileWriter create(const std::string& path, std::shared_ptr<SysIo> io,
                           std::size_t buffer_bytes = kDefaultBufferBytes);
  ~FileWriter();
  FileWriter(FileWriter&& other) noexcept;
  FileWriter& operator=(FileWriter&& other) noexcept;
  FileWriter(const FileWriter&) = delete;
  FileWriter& operator=(const FileWriter&) = delete;

  // Buffers the bytes (writing the buffer out first when they do not fit). Returns ok().
  bool append(const void* data, std::size_t size);
  bool append(std::string_view text) { return append(text.data(), text.size()); }
  // Hands the buffer to the kernel (survives a crash of this process, not a power cut).
  bool flush();
  // flush() then fsync(2): on disk.
  bool sync();
  // flush(), then closes the descriptor (close errors count as failures too).
  bool close();

  bool is_open() const { return fd_ >= 0; }
  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  int error_errno() const { return errno_; }
  const std::string& path() const { return path_; }
  // Bytes accepted by append() so far (buffered or written).
  uint64_t bytes() const { return bytes_; }
  // Bytes handed to the kernel so far.
  uint64_t bytes_written() const { return written_; }

 private:
  bool write_all(const uint8_t* data, std::size_t size);
  void fail(const std::string& what, int err);

  std::string path_;
  std::shared_ptr<SysIo> io_;
  int fd_ = -1;
  std::vector<uint8_t> buffer_;
  std::size_t used_ = 0;
  uint64_t bytes_ = 0;
  uint64_t written_ = 0;
  std::string error_;
  int errno_ = 0;
};

}  // namespace egomi::recorder
