// FileWriter: buffered append-only file over SysIo, sticky first error.
#include "capture_svc/recorder/file_writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

#include "capture_svc/recorder/recorder_error.hpp"

namespace egomi::recorder {

FileWriter FileWriter::create(const std::string& path, std::shared_ptr<SysIo> io,
                              std::size_t buffer_bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw RecorderError(errno_message("open", path, errno));
  FileWriter w;
  w.path_ = path;
  w.io_ = io ? std::move(io) : SysIo::system();
  w.fd_ = fd;
  w.buffer_.resize(buffer_bytes > 0 ? buffer_bytes : 1);
  return w;
}

FileWriter::~FileWriter() {
  if (fd_ >= 0) {
    flush();
    ::close(fd_);
  }
}

FileWriter::FileWriter(FileWriter&& other) noexcept
    : path_(std::move(other.path_)),
      io_(std::move(other.io_)),
      fd_(std::exchange(other.fd_, -1)),
      buffer_(std::move(other.buffer_)),
      used_(std::exchange(other.used_, 0)),
      bytes_(other.bytes_),
      written_(other.written_),
      error_(std::move(other.error_)),
      errno_(other.errno_) {}

FileWriter& FileWriter::operator=(FileWriter&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) {
      flush();
      ::close(fd_);
    }
    path_ = std::move(other.path_);
    io_ = std::move(other.io_);
    fd_ = std::exchange(other.fd_, -1);
    buffer_ = std::move(other.buffer_);
    used_ = std::exchange(other.used_, 0);
    bytes_ = other.bytes_;
    written_ = other.written_;
    error_ = std::move(other.error_);
    errno_ = other.errno_;
  }
  return *this;
}

void FileWriter::fail(const std::string& what, int err) {
  if (!error_.empty()) return;
  errno_ = err;
  error_ = errno_message(what, path_, err);
}

bool FileWriter::write_all(const uint8_t* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = io_->write(fd_, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("write", errno);
      return false;
    }
    if (n == 0) {
      fail("write (no progress)", EIO);
      return false;
    }
    data += n;
    size -= static_cast<std::size_t>(n);
    written_ += static_cast<uint64_t>(n);
  }
  return true;
}

bool FileWriter::append(const void* data, std::size_t size) {
  if (!ok() || fd_ < 0) return false;
  const auto* bytes = static_cast<const uint8_t*>(data);
  if (used_ + size > buffer_.size()) {
    if (!flush()) return false;
    if (size > buffer_.size()) {
      if (!write_all(bytes, size)) return false;
      bytes_ += size;
      return true;
    }
  }
  std::memcpy(buffer_.data() + used_, bytes, size);
  used_ += size;
  bytes_ += size;
  return true;
}

bool FileWriter::flush() {
  if (!ok() || fd_ < 0) return false;
  if (used_ == 0) return true;
  const std::size_t n = std::exchange(used_, 0);
  return write_all(buffer_.data(), n);
}

bool FileWriter::sync() {
  if (!flush()) return false;
  if (io_->fsync(fd_) != 0) {
    fail("fsync", errno);
    return false;
  }
  return true;
}

bool FileWriter::close() {
  if (fd_ < 0) return ok();
  flush();
  const int fd = std::exchange(fd_, -1);
  if (::close(fd) != 0) fail("close", errno);
  return ok();
}

}  // namespace egomi::recorder
