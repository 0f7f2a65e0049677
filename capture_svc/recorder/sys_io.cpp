// SysIo: the plain system calls.
#include "capture_svc/recorder/sys_io.hpp"

#include <unistd.h>

namespace egomi::recorder {

ssize_t SysIo::write(int fd, const void* data, std::size_t size) { return ::write(fd, data, size); }

int SysIo::fsync(int fd) { return ::fsync(fd); }

std::shared_ptr<SysIo> SysIo::system() {
  static const std::shared_ptr<SysIo> io = std::make_shared<SysIo>();
  return io;
}

}  // namespace egomi::recorder
