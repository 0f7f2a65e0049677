// A pseudo-terminal pair standing in for the gripper's RS-485 adapter: the simulator owns
// the master side; the driver opens the slave path (/dev/pts/N) like a serial device.
// An optional symlink (link_path) gives the driver a stable device name across unplugs.
// The pair keeps its own slave descriptor open, so the master does not see a hang-up
// whenever the driver closes and reopens the device.
//
// Move-only: a moved-from pair owns nothing. Closing (destructor or close()) removes the
// symlink; the driver's open descriptor then fails with EIO, as a pulled USB adapter does.
// Throws std::runtime_error (with errno text) when the pty cannot be created.
#pragma once

#include <string>

namespace egomi::gripper {

class PtyPair {
 public:
  PtyPair() = default;
  static PtyPair open(const std::string& link_path = "");
  ~PtyPair();
  PtyPair(PtyPair&& other) noexcept;
  PtyPair& operator=(PtyPair&& other) noexcept;
  PtyPair(const PtyPair&) = delete;
  PtyPair& operator=(const PtyPair&) = delete;

  bool is_open() const { return master_fd_ >= 0; }
  int master_fd() const { return master_fd_; }
  const std::string& slave_path() const { return slave_path_; }
  // The path a driver should open: the link when there is one, else the slave path.
  const std::string& device_path() const { return link_path_.empty() ? slave_path_ : link_path_; }
  void close();

 private:
  int master_fd_ = -1;
  int keeper_fd_ = -1;
  std::string slave_path_;
  std::string link_path_;
};

}  // namespace egomi::gripper
