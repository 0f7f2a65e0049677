// Our UdpBus against real python-can 4.1 (Debian python3-can) on its `udp_multicast`
// interface, both directions. python-can's socket follows the default route, so the test
// creates a network namespace of its own (egomi-can-<pid>: lo up, 224.0.0.0/4 routed to lo),
// runs python-can in it with `ip netns exec`, and enters it itself (setns) for our side, so no
// datagram can reach a real network. The namespace is deleted at the end, also on failure;
// namespaces left by killed runs are removed at the start. Skips loudly when python3-can or
// `ip netns` is unavailable. Every wait is bounded.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "services/can/udp_bus.hpp"
#include "services/core/clock.hpp"

extern char** environ;

namespace egomi::can {
namespace {

constexpr const char* kPython = "/usr/bin/python3";
constexpr double kPeerTimeout_s = 5.0;
constexpr int64_t kWaitNs = 10'000'000'000;

// Runs a fixed command line, returns its exit status and (in *output) stdout+stderr.
int run(const std::string& command, std::string* output = nullptr) {
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return -1;
  std::string text;
  char buf[256];
  while (std::fgets(buf, sizeof buf, pipe) != nullptr) text += buf;
  const int status = ::pclose(pipe);
  if (output != nullptr) *output = text;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// True when no process pid runs any more (gone, or a zombie nobody reaped yet).
bool process_gone(long pid) {
  if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) return true;
  char buf[512] = {};
  const int fd = ::open(("/proc/" + std::to_string(pid) + "/stat").c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return errno == ENOENT;
  const ssize_t n = ::read(fd, buf, sizeof buf - 1);
  ::close(fd);
  const std::string text(buf, n > 0 ? static_cast<std::size_t>(n) : 0);
  const std::size_t paren = text.rfind(") ");
  return paren != std::string::npos && paren + 2 < text.size() && text[paren + 2] == 'Z';
}

// Removes namespaces of earlier runs whose process is gone (a run killed by a timeout).
void remove_stale_namespaces() {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/run/netns", ec)) {
    const std::string name = entry.path().filename();
    if (name.rfind("egomi-can-", 0) != 0) continue;
    const long pid = std::strtol(name.c_str() + 10, nullptr, 10);
    if (pid > 0 && pid != ::getpid() && process_gone(pid)) {
      run("ip netns del " + name);
    }
  }
}

// A network namespace of this test, deleted on destruction.
class TestNamespace {
 public:
  TestNamespace() : name_("egomi-can-" + std::to_string(::getpid())) {
    remove_stale_namespaces();
    run("ip netns del " + name_);
    if (run("ip netns add " + name_, &error_) != 0) {
      return;
    }
    created_ = true;
    std::string out;
    if (run("ip -n " + name_ + " link set lo up", &out) != 0 ||
        run("ip -n " + name_ + " route add 224.0.0.0/4 dev lo", &out) != 0) {
      error_ = out;
      return;
    }
    ok_ = true;
  }
  ~TestNamespace() {
    if (created_) run("ip netns del " + name_);
  }
  TestNamespace(const TestNamespace&) = delete;
  TestNamespace& operator=(const TestNamespace&) = delete;

  bool ok() const { return ok_; }
  const std::string& name() const { return name_; }
  const std::string& error() const { return error_; }

 private:
  std::string name_;
  std::string error_;
  bool created_ = false;
  bool ok_ = false;
};

// Moves the calling thread into a named network namespace and back on destruction.
class EnterNamespace {
 public:
  explicit EnterNamespace(const std::string& name) {
    original_ = ::open("/proc/thread-self/ns/net", O_RDONLY | O_CLOEXEC);
    const int target = ::open(("/run/netns/" + name).c_str(), O_RDONLY | O_CLOEXEC);
    if (original_ < 0 || target < 0) {
      error_ = std::string("open namespace: ") + std::strerror(errno);
    } else if (::setns(target, CLONE_NEWNET) != 0) {
      error_ = std::string("setns: ") + std::strerror(errno);
    } else {
      entered_ = true;
    }
    if (target >= 0) ::close(target);
  }
  ~EnterNamespace() {
    if (entered_) ::setns(original_, CLONE_NEWNET);
    if (original_ >= 0) ::close(original_);
  }
  EnterNamespace(const EnterNamespace&) = delete;
  EnterNamespace& operator=(const EnterNamespace&) = delete;

  bool entered() const { return entered_; }
  const std::string& error() const { return error_; }

 private:
  int original_ = -1;
  bool entered_ = false;
  std::string error_;
};

// The python-can peer process, its stdout and stderr on one pipe; killed on destruction.
class Peer {
 public:
  explicit Peer(const std::vector<std::string>& argv) {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) return;
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[1], 1);
    posix_spawn_file_actions_adddup2(&actions, fds[1], 2);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    if (::posix_spawnp(&pid_, args[0], &actions, nullptr, args.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
    ::close(fds[1]);
    out_fd_ = fds[0];
  }
  ~Peer() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    if (out_fd_ >= 0) ::close(out_fd_);
  }
  Peer(const Peer&) = delete;
  Peer& operator=(const Peer&) = delete;

  bool started() const { return pid_ > 0; }

  // The next line of output, or "" on end of output or after timeout_s.
  std::string line(double timeout_s) {
    const int64_t deadline_ns = monotonic_ns() + s_to_ns(timeout_s);
    for (;;) {
      const std::size_t nl = buffer_.find('\n');
      if (nl != std::string::npos) {
        std::string out = buffer_.substr(0, nl);
        buffer_.erase(0, nl + 1);
        transcript_ += out + "\n";
        return out;
      }
      const int64_t left_ms = (deadline_ns - monotonic_ns()) / 1'000'000;
      if (left_ms <= 0) return "";
      pollfd pfd{out_fd_, POLLIN, 0};
      if (::poll(&pfd, 1, static_cast<int>(left_ms)) <= 0) continue;
      char buf[512];
      const ssize_t n = ::read(out_fd_, buf, sizeof buf);
      if (n <= 0) return "";
      buffer_.append(buf, static_cast<std::size_t>(n));
    }
  }

  // Waits (bounded) for the exit status; -1 on timeout or signal.
  int wait(double timeout_s) {
    const int64_t deadline_ns = monotonic_ns() + s_to_ns(timeout_s);
    while (monotonic_ns() < deadline_ns) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      ::usleep(10'000);
    }
    return -1;
  }

  std::string transcript() {
    std::string rest;
    while (!(rest = line(0.2)).empty()) {
    }
    return transcript_ + buffer_;
  }

 private:
  pid_t pid_ = -1;
  int out_fd_ = -1;
  std::string buffer_;
  std::string transcript_;
};

CanFrame frame_of(uint32_t id, std::vector<uint8_t> bytes, bool extended = false, bool fd = false) {
  CanFrame f;
  f.id = id;
  f.extended = extended;
  f.fd = fd;
  f.brs = fd;
  f.len = static_cast<uint8_t>(bytes.size());
  for (std::size_t i = 0; i < bytes.size(); ++i) f.data[i] = bytes[i];
  return f;
}

TEST(can_python_interop, BothDirectionsWithPythonCan) {
  std::string out;
  if (run(std::string(kPython) + " -c 'import can, msgpack; assert can.__version__ >= \"4\"'",
          &out) != 0) {
    GTEST_SKIP() << "SKIPPED LOUDLY: python-can (with msgpack) is not importable by " << kPython
                 << " (apt-get install -y python3-can): " << out;
  }
  TestNamespace ns;
  if (!ns.ok()) {
    GTEST_SKIP() << "SKIPPED LOUDLY: cannot set up network namespace " << ns.name()
                 << " (ip netns needs root / CAP_SYS_ADMIN): " << ns.error();
  }
  EnterNamespace inside(ns.name());
  ASSERT_TRUE(inside.entered()) << inside.error();

  UdpBusOptions options;
  options.group = "239.74.163.2";  // python-can's default group: the namespace isolates us
  options.port = 43113;
  options.fd = true;
  UdpBus bus(options);

  const std::vector<CanFrame> ours = {
      frame_of(0x011, {0x01, 0x7F, 0xFF}),
      frame_of(0x7FF, {1, 2, 3, 4, 5, 6, 7, 8}),
      frame_of(0x1ABCDE0F, {0xCA, 0xFE}, /*extended=*/true),
      frame_of(0x123, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}, false, /*fd=*/true),
  };
  const std::vector<std::string> expected_rx = {
      "RX id=0x11 ext=0 dlc=3 data=017fff fd=0 brs=0 remote=0 error=0",
      "RX id=0x7ff ext=0 dlc=8 data=0102030405060708 fd=0 brs=0 remote=0 error=0",
      "RX id=0x1abcde0f ext=1 dlc=2 data=cafe fd=0 brs=0 remote=0 error=0",
      "RX id=0x123 ext=0 dlc=12 data=000102030405060708090a0b fd=1 brs=1 remote=0 error=0",
  };

  Peer peer({"ip", "netns", "exec", ns.name(), kPython, EGOMI_CAN_PYTHON_PEER, options.group,
             std::to_string(options.port), std::to_string(ours.size()),
             std::to_string(kPeerTimeout_s)});
  ASSERT_TRUE(peer.started());
  ASSERT_EQ(peer.line(15.0), "READY") << peer.transcript();

  // Ours -> python-can.
  for (const CanFrame& f : ours) ASSERT_TRUE(bus.send(f)) << bus.last_error();
  for (const std::string& want : expected_rx) {
    EXPECT_EQ(peer.line(kPeerTimeout_s + 1.0), want) << peer.transcript();
  }
  ASSERT_EQ(peer.line(kPeerTimeout_s + 1.0), "SENT 3") << peer.transcript();

  // python-can -> ours.
  std::vector<std::string> got;
  CanFrame frame;
  while (got.size() < 3 && bus.receive(&frame, monotonic_ns() + kWaitNs) == RecvStatus::kFrame) {
    got.push_back(to_string(frame));
    EXPECT_GT(frame.stamp_ns, 0);  // python-can sends timestamp 0: our receive time instead
  }
  EXPECT_EQ(got, (std::vector<std::string>{
                     "0x321 [2] de ad",
                     "0x1abcde01 [8] 01 02 03 04 05 06 07 08",  // python-can's default: extended
                     "0x055 [16] FD BRS 00 01 02 03 04 05 06 07 08 09 0a 0b 0c 0d 0e 0f"}));
  EXPECT_EQ(bus.counters().own_dropped.load(), ours.size());
  EXPECT_EQ(bus.counters().malformed.load(), 0u);
  EXPECT_EQ(peer.wait(10.0), 0) << peer.transcript();
}

}  // namespace
}  // namespace egomi::can
