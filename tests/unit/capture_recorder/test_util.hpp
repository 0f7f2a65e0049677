// Helpers of the recorder's unit tests: a temporary folder removed at the end, a SysIo
// that fails with a chosen errno once a byte budget is spent (the fault seam), synthetic
// frames, and whole-file reads.
#pragma once

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <atomic>

#include "capture_svc/recorder/samples.hpp"
#include "capture_svc/recorder/sys_io.hpp"

#include "tests/support/temp_dir.hpp"

namespace egomi::recorder::test {

using egomi::testing::TempDir;

// Fails every write(2) (and fsync when fail_fsync) with err once budget_bytes are written.
class FailingIo final : public SysIo {
 public:
  FailingIo(int64_t budget_bytes, int err) : budget_(budget_bytes), err_(err) {}
  ssize_t write(int fd, const void* data, std::size_t size) override {
    if (budget_.fetch_sub(static_cast<int64_t>(size)) < static_cast<int64_t>(size)) {
      failures_.fetch_add(1);
      errno = err_;
      return -1;
    }
    return SysIo::write(fd, data, size);
  }
  int fsync(int fd) override {
    if (budget_.load() < 0) {
      errno = err_;
      return -1;
    }
    return SysIo::fsync(fd);
  }
  void set_budget(int64_t b) { budget_.store(b); }
  int failures() const { return failures_.load(); }

 private:
  std::atomic<int64_t> budget_;
  const int err_;
  std::atomic<int> failures_{0};
};

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// An RGB frame whose content moves with n (so the encoder has something to do).
inline std::vector<uint8_t> synthetic_rgb(int w, int h, int n) {
  std::vector<uint8_t> px(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      uint8_t* p = px.data() + (static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)) * 3;
      p[0] = static_cast<uint8_t>(x + n * 4);
      p[1] = static_cast<uint8_t>(y + n * 2);
      p[2] = static_cast<uint8_t>((x ^ y) + n);
    }
  }
  return px;
}

inline FrameView view_of(const std::vector<uint8_t>& px, int w, int h, int64_t stamp_ns) {
  FrameView f;
  f.data = px.data();
  f.width_px = w;
  f.height_px = h;
  f.step_bytes = static_cast<std::size_t>(w) * 3;
  f.format = PixelFormat::kRgb8;
  f.stamp_ns = stamp_ns;
  return f;
}

}  // namespace egomi::recorder::test
