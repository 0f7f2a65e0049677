// The launcher's end of the sd_notify protocol: a unix datagram socket in the abstract
// namespace with SO_PASSCRED, so every message arrives with its sender's pid (as systemd's
// NotifyAccess=main needs). Children find it through NOTIFY_SOCKET=@NAME; libsystemd's
// sd_notify() (services/core/systemd_notify.cpp) sends READY=1, WATCHDOG=1, STOPPING=1.
// Single-threaded: owned and read by the supervisor loop only.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace egomi::launch {

struct NotifyMessage {
  pid_t pid = 0;                   // the sender (kernel-checked credentials)
  std::vector<std::string> fields; // "READY=1", "WATCHDOG=1", "STATUS=..."
};

class NotifySocket {
 public:
  // Binds a fresh abstract address. Throws std::system_error (with errno) on failure.
  NotifySocket();
  ~NotifySocket();
  NotifySocket(const NotifySocket&) = delete;
  NotifySocket& operator=(const NotifySocket&) = delete;

  int fd() const { return fd_; }
  // The value for NOTIFY_SOCKET ("@egomi-launch/...").
  const std::string& address() const { return address_; }
  // Every datagram queued now (non-blocking). Passed file descriptors are closed.
  std::vector<NotifyMessage> receive();

 private:
  int fd_ = -1;
  std::string address_;
};

}  // namespace egomi::launch
