// vcan_smoke: proves the QEMU guest harness independently of the project's CAN code. Plain
// SocketCAN on vcan0: two CAN_RAW sockets, error frames enabled, a receive filter, classic
// and FD frames both ways, an error frame delivered only to the socket that asked for it, and
// a burst of 10,000 frames. Exit 0 when every check holds, 1 otherwise; 77 (skip) where the
// kernel has no CAN, unless EGOMI_REQUIRE_CAN=1 (set by the guest), which makes that a
// failure.
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>

namespace {

int g_failures = 0;

void check(bool ok, const std::string& what) {
  std::printf("%s %s\n", ok ? "[ OK ]" : "[FAIL]", what.c_str());
  if (!ok) ++g_failures;
}

std::string errno_text() {
  return std::string(std::strerror(errno)) + " (errno " + std::to_string(errno) + ")";
}

class Socket {
 public:
  explicit Socket(int fd) : fd_(fd) {}
  Socket(const Socket&) = delete;
  Socket& operator=(const Socket&) = delete;
  ~Socket() {
    if (fd_ >= 0) ::close(fd_);
  }
  int fd() const { return fd_; }

 private:
  int fd_;
};

bool bind_to(int fd, unsigned ifindex) {
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(ifindex);
  return ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
}

template <typename T>
bool set_opt(int fd, int level, int name, const T& value) {
  return ::setsockopt(fd, level, name, &value, sizeof value) == 0;
}

bool send_frame(int fd, const canfd_frame& f, bool fd_frame) {
  const auto size = fd_frame ? CANFD_MTU : CAN_MTU;
  return ::write(fd, &f, size) == static_cast<ssize_t>(size);
}

// One frame, or nothing within timeout_ms. `size` tells classic (CAN_MTU) from FD (CANFD_MTU).
std::optional<canfd_frame> receive(int fd, int timeout_ms, ssize_t* size = nullptr) {
  pollfd p{fd, POLLIN, 0};
  if (::poll(&p, 1, timeout_ms) != 1) return std::nullopt;
  canfd_frame f{};
  const ssize_t n = ::read(fd, &f, sizeof f);
  if (n != static_cast<ssize_t>(CAN_MTU) && n != static_cast<ssize_t>(CANFD_MTU))
    return std::nullopt;
  if (size) *size = n;
  return f;
}

canfd_frame classic(canid_t id, std::initializer_list<unsigned char> data) {
  canfd_frame f{};
  f.can_id = id;
  f.len = static_cast<unsigned char>(data.size());
  std::memcpy(f.data, data.begin(), data.size());
  return f;
}

}  // namespace

int main() {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  const char* require = std::getenv("EGOMI_REQUIRE_CAN");
  const bool required = require && std::string(require) == "1";

  Socket a(::socket(PF_CAN, SOCK_RAW, CAN_RAW));
  if (a.fd() < 0) {
    std::printf("socket(PF_CAN, SOCK_RAW, CAN_RAW): %s\n", errno_text().c_str());
    if (!required) {
      std::printf("no SocketCAN in this kernel: skipped (EGOMI_REQUIRE_CAN=1 makes this fail)\n");
      return 77;
    }
    return 1;
  }
  Socket b(::socket(PF_CAN, SOCK_RAW, CAN_RAW));
  check(b.fd() >= 0, "second CAN_RAW socket");
  const unsigned ifindex = ::if_nametoindex("vcan0");
  check(ifindex != 0, "vcan0 exists (if_nametoindex)");
  if (b.fd() < 0 || ifindex == 0) return 1;

  // Error frames on b only; both sockets take CAN FD frames.
  const can_err_mask_t err_mask = CAN_ERR_MASK;
  check(set_opt(b.fd(), SOL_CAN_RAW, CAN_RAW_ERR_FILTER, err_mask),
        "enable error frames (CAN_RAW_ERR_FILTER)");
  can_err_mask_t read_back = 0;
  socklen_t len = sizeof read_back;
  check(::getsockopt(b.fd(), SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &read_back, &len) == 0 &&
            read_back == err_mask,
        "error filter reads back");
  const int on = 1;
  check(set_opt(a.fd(), SOL_CAN_RAW, CAN_RAW_FD_FRAMES, on), "a: CAN_RAW_FD_FRAMES");
  check(set_opt(b.fd(), SOL_CAN_RAW, CAN_RAW_FD_FRAMES, on), "b: CAN_RAW_FD_FRAMES");
  // b accepts standard id 0x123 and the extended ids 0x1ABCDE00..0x1ABCDEFF only.
  const can_filter filters[2] = {
      {0x123, CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_SFF_MASK},
      {CAN_EFF_FLAG | 0x1ABCDE00, CAN_EFF_FLAG | CAN_RTR_FLAG | 0x1FFFFF00},
  };
  check(::setsockopt(b.fd(), SOL_CAN_RAW, CAN_RAW_FILTER, filters, sizeof filters) == 0,
        "b: receive filter");
  check(bind_to(a.fd(), ifindex), "bind a to vcan0");
  check(bind_to(b.fd(), ifindex), "bind b to vcan0");
  if (g_failures) return 1;

  // a -> b through the filter: 0x100 and 0x124 are dropped, 0x123 and the extended frame pass.
  check(send_frame(a.fd(), classic(0x100, {1}), false), "send 0x100 (filtered out)");
  check(send_frame(a.fd(), classic(0x123, {0xde, 0xad, 0xbe, 0xef}), false), "send 0x123");
  check(send_frame(a.fd(), classic(0x124, {2}), false), "send 0x124 (filtered out)");
  check(send_frame(a.fd(), classic(CAN_EFF_FLAG | 0x1ABCDE42, {1, 2, 3, 4, 5, 6, 7, 8}), false),
        "send extended 0x1ABCDE42");
  ssize_t size = 0;
  auto f = receive(b.fd(), 1000, &size);
  check(f && f->can_id == 0x123 && f->len == 4 && f->data[0] == 0xde && f->data[3] == 0xef &&
            size == static_cast<ssize_t>(CAN_MTU),
        "b receives 0x123 with its data as a classic frame");
  f = receive(b.fd(), 1000);
  check(f && f->can_id == (CAN_EFF_FLAG | 0x1ABCDE42) && f->len == 8 && f->data[7] == 8,
        "b receives extended 0x1ABCDE42");
  check(!receive(b.fd(), 100), "b receives nothing else (filter holds)");
  check(!receive(a.fd(), 100), "a does not receive its own frames");

  // b -> a, CAN FD with 64 bytes and bit-rate switch; a has no filter.
  canfd_frame fdf{};
  fdf.can_id = 0x321;
  fdf.len = 64;
  fdf.flags = CANFD_BRS;
  for (int i = 0; i < 64; ++i) fdf.data[i] = static_cast<unsigned char>(i * 3);
  check(send_frame(b.fd(), fdf, true), "b sends a 64-byte CAN FD frame");
  f = receive(a.fd(), 1000, &size);
  check(f && size == static_cast<ssize_t>(CANFD_MTU) && f->can_id == 0x321 && f->len == 64 &&
            (f->flags & CANFD_BRS) && std::memcmp(f->data, fdf.data, 64) == 0,
        "a receives the FD frame intact");

  // An error frame reaches b (error mask set) and not a (no error mask).
  check(send_frame(a.fd(), classic(CAN_ERR_FLAG | CAN_ERR_BUSOFF, {0, 0, 0, 0, 0, 0, 0, 0}), false),
        "send an error frame (bus-off)");
  f = receive(b.fd(), 1000);
  check(f && (f->can_id & CAN_ERR_FLAG) && (f->can_id & CAN_ERR_BUSOFF),
        "b receives the error frame");
  check(!receive(a.fd(), 100), "a (no error mask) receives no error frame");

  // Burst: 10,000 frames a -> b, in order, in batches small enough for the receive buffer.
  constexpr int kFrames = 10000;
  constexpr int kBatch = 32;
  int received = 0;
  bool in_order = true;
  const auto t0 = std::chrono::steady_clock::now();
  for (int sent = 0; sent < kFrames;) {
    for (int i = 0; i < kBatch && sent < kFrames; ++i, ++sent) {
      auto fr = classic(
          0x123, {static_cast<unsigned char>(sent & 0xff), static_cast<unsigned char>(sent >> 8)});
      if (!send_frame(a.fd(), fr, false)) {
        check(false, "burst send: " + errno_text());
        return 1;
      }
    }
    while (received < sent) {
      auto fr = receive(b.fd(), 1000);
      if (!fr) break;
      if (fr->data[0] != (received & 0xff) || fr->data[1] != (received >> 8)) in_order = false;
      ++received;
    }
    if (received < sent) break;
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  check(received == kFrames && in_order,
        "burst: " + std::to_string(received) + "/" + std::to_string(kFrames) + " frames in order");
  std::printf("burst rate: %.0f frames/s\n", received / s);

  std::printf("vcan_smoke: %d failure(s)\n", g_failures);
  return g_failures == 0 ? 0 : 1;
}
