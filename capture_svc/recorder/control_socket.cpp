// ControlSocket: a Unix stream socket, one line in, one line out.
#include "capture_svc/recorder/control_socket.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <cerrno>
#include <cstring>

#include "capture_svc/recorder/recorder_error.hpp"

namespace egomi::recorder {
namespace {

sockaddr_un address_of(const std::string& path) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof addr.sun_path) {
    throw RecorderError("control socket path '" + path + "' is empty or longer than " +
                        std::to_string(sizeof addr.sun_path - 1) + " bytes");
  }
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  return addr;
}

int connect_to(const std::string& path) {
  const sockaddr_un addr = address_of(path);
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw RecorderError(errno_message("socket for", path, errno));
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const int err = errno;
    ::close(fd);
    errno = err;
    return -1;
  }
  return fd;
}

void set_timeout(int fd, double timeout_s) {
  timeval tv{};
  tv.tv_sec = static_cast<time_t>(timeout_s);
  tv.tv_usec = static_cast<suseconds_t>((timeout_s - static_cast<double>(tv.tv_sec)) * 1e6);
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
}

bool write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::send(fd, text.data() + done, text.size() - done, MSG_NOSIGNAL);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

// Reads up to the first '\n' (at most 64 KiB). False on error, timeout or a closed peer.
bool read_line(int fd, std::string& line) {
  line.clear();
  char buf[1024];
  while (line.size() < 64 * 1024) {
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    if (n == 0) return !line.empty();
    line.append(buf, static_cast<std::size_t>(n));
    const auto nl = line.find('\n');
    if (nl != std::string::npos) {
      line.resize(nl);
      return true;
    }
  }
  return false;
}

}  // namespace

ControlSocket::ControlSocket(std::string path, Handler handler)
    : path_(std::move(path)), handler_(std::move(handler)) {
  const sockaddr_un addr = address_of(path_);
  if (::access(path_.c_str(), F_OK) == 0) {
    const int other = connect_to(path_);
    if (other >= 0) {
      ::close(other);
      throw RecorderError("control socket '" + path_ + "' is in use: another recorder is running");
    }
    if (::unlink(path_.c_str()) != 0) throw RecorderError(errno_message("unlink stale socket", path_, errno));
  }
  fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw RecorderError(errno_message("socket for", path_, errno));
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0 || ::listen(fd_, 4) != 0) {
    const int err = errno;
    ::close(fd_);
    throw RecorderError(errno_message("bind/listen", path_, err));
  }
  thread_ = std::thread([this] { run(); });
}

ControlSocket::~ControlSocket() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
  ::close(fd_);
  ::unlink(path_.c_str());
}

void ControlSocket::run() noexcept {
  while (!stop_.load()) {
    pollfd p{fd_, POLLIN, 0};
    const int r = ::poll(&p, 1, 100);
    if (r < 0 && errno != EINTR) {
      spdlog::error("control socket '{}': poll: {}", path_, std::strerror(errno));
      return;
    }
    if (r <= 0) continue;
    const int client = ::accept4(fd_, nullptr, nullptr, SOCK_CLOEXEC);
    if (client < 0) {
      if (errno != EINTR && errno != EAGAIN) spdlog::warn("control socket '{}': accept: {}", path_, std::strerror(errno));
      continue;
    }
    serve(client);
    ::close(client);
  }
}

void ControlSocket::serve(int client) {
  set_timeout(client, 1.0);
  std::string request;
  if (!read_line(client, request)) return;
  std::string reply;
  try {
    reply = handler_(request);
  } catch (const std::exception& e) {
    reply = nlohmann::json{{"ok", false}, {"error", e.what()}}.dump();
  }
  if (!write_all(client, reply + "\n")) {
    spdlog::warn("control socket '{}': reply not sent: {}", path_, std::strerror(errno));
  }
}

std::string control_request(const std::string& path, const std::string& request, double timeout_s) {
  const int fd = connect_to(path);
  if (fd < 0) {
    throw RecorderError(errno_message("connect to the recorder service at", path, errno) +
                        " (is egomi_recorder_svc running?)");
  }
  set_timeout(fd, timeout_s);
  std::string reply;
  const bool sent = write_all(fd, request + "\n");
  const int send_err = errno;
  const bool got = sent && read_line(fd, reply);
  const int recv_err = errno;
  ::close(fd);
  if (!sent) throw RecorderError(errno_message("send to", path, send_err));
  if (!got) throw RecorderError(errno_message("no reply from", path, recv_err));
  return reply;
}

}  // namespace egomi::recorder
