// The system calls through which the recorder writes files: write(2) and fsync(2). The
// default forwards to the kernel; tests derive from it to inject ENOSPC or EIO on the Nth
// call (the file-writer seam), since a full disk cannot be assumed on a test machine.
//
// Threading: the default is stateless and safe from any thread; a test double must be too
// (several camera threads share one instance).
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <memory>

namespace egomi::recorder {

class SysIo {
 public:
  virtual ~SysIo() = default;
  // As write(2): bytes written, or -1 with errno set.
  virtual ssize_t write(int fd, const void* data, std::size_t size);
  // As fsync(2): 0, or -1 with errno set.
  virtual int fsync(int fd);

  // The process-wide default (plain system calls).
  static std::shared_ptr<SysIo> system();
};

}  // namespace egomi::recorder
