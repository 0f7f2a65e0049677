// Pseudo-terminal pair with an optional stable symlink (see pty_pair.hpp).
#include "gripper_driver/pty_pair.hpp"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace egomi::gripper {
namespace {

[[noreturn]] void fail(const std::string& what) {
  throw std::runtime_error("pty: " + what + ": " + std::strerror(errno));
}

}  // namespace

PtyPair PtyPair::open(const std::string& link_path) {
  PtyPair p;
  p.master_fd_ = posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (p.master_fd_ < 0) fail("posix_openpt");
  if (grantpt(p.master_fd_) != 0) fail("grantpt");
  if (unlockpt(p.master_fd_) != 0) fail("unlockpt");
  char name[128];
  if (ptsname_r(p.master_fd_, name, sizeof(name)) != 0) fail("ptsname_r");
  p.slave_path_ = name;
  p.keeper_fd_ = ::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (p.keeper_fd_ < 0) fail("open " + p.slave_path_);
  termios tio{};
  if (tcgetattr(p.keeper_fd_, &tio) != 0) fail("tcgetattr");
  cfmakeraw(&tio);
  if (tcsetattr(p.keeper_fd_, TCSANOW, &tio) != 0) fail("tcsetattr");
  const int flags = fcntl(p.master_fd_, F_GETFL);
  if (flags < 0 || fcntl(p.master_fd_, F_SETFL, flags | O_NONBLOCK) != 0) fail("O_NONBLOCK");
  if (!link_path.empty()) {
    const std::string tmp = link_path + ".tmp" + std::to_string(getpid());
    ::unlink(tmp.c_str());
    if (::symlink(p.slave_path_.c_str(), tmp.c_str()) != 0) fail("symlink " + tmp);
    if (::rename(tmp.c_str(), link_path.c_str()) != 0) fail("rename to " + link_path);
    p.link_path_ = link_path;
  }
  return p;
}

PtyPair::~PtyPair() { close(); }

PtyPair::PtyPair(PtyPair&& other) noexcept
    : master_fd_(std::exchange(other.master_fd_, -1)),
      keeper_fd_(std::exchange(other.keeper_fd_, -1)),
      slave_path_(std::move(other.slave_path_)),
      link_path_(std::exchange(other.link_path_, std::string())) {}

PtyPair& PtyPair::operator=(PtyPair&& other) noexcept {
  if (this != &other) {
    close();
    master_fd_ = std::exchange(other.master_fd_, -1);
    keeper_fd_ = std::exchange(other.keeper_fd_, -1);
    slave_path_ = std::move(other.slave_path_);
    link_path_ = std::exchange(other.link_path_, std::string());
  }
  return *this;
}

void PtyPair::close() {
  if (!link_path_.empty()) ::unlink(link_path_.c_str());
  link_path_.clear();
  if (keeper_fd_ >= 0) ::close(keeper_fd_);
  if (master_fd_ >= 0) ::close(master_fd_);
  keeper_fd_ = -1;
  master_fd_ = -1;
}

}  // namespace egomi::gripper
