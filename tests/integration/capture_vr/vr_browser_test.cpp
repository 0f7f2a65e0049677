// egomi_vr_svc as a process on plain HTTP (127.0.0.1, a free port), the real page in
// headless Debian chromium (localhost only, its own temporary profile) with the stand-in
// navigator.xr of fake-xr.js (loaded by ?xr=fake from the test's copy of the page), checked
// on DDS: vr/frame carries the fake's known poses converted to the robot convention, seq
// +1 per frame, stamps on the host clock and the predicted display time mapped through the
// clock offset; gripper/left/command follows the fake trigger at >= 50 Hz and stops once
// the fake stops producing frames. The page's reticle is checked by the fake in the
// browser (read back from the WebGL canvas) and reported on chromium's log.
#include <gtest/gtest.h>
#include <signal.h>
#include <stdlib.h>
#include <unistd.h>

#include <Eigen/Core>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <regex>
#include <sstream>
#include <thread>
#include <vector>

#include "egomi_msgs/Gripper.h"
#include "egomi_msgs/Health.h"
#include "egomi_msgs/Vr.h"
#include "services/core/clock.hpp"
#include "services/dds/reader.hpp"
#include "services/dds/topics.hpp"
#include "services/math/trigger_mapping.hpp"
#include "tests/support/dds_harness.hpp"
#include "tests/support/process.hpp"

namespace egomi::testing {
namespace {

constexpr int kFakeFrames = 360;            // 5 s at 72 Hz
constexpr double kDbwTimeout_s = 0.3;
const char* kChromium = "/usr/bin/chromium";

struct Received {
  msg::VrFrame frame;
  int64_t rx_mono_ns;
};
struct Command {
  int64_t stamp_ns;
  float closure;
  int64_t rx_mono_ns;
};

class VrBrowser : public ::testing::Test {
 protected:
  void SetUp() override {
    start_real_ns_ = realtime_ns();
    char tmpl[] = "/tmp/egomi-vr-browser-XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    const std::filesystem::path share =
        std::filesystem::path(project_binary("egomi_vr_svc")).parent_path().parent_path() / "share/egomi/vr";
    std::filesystem::copy(share, dir_ / "web", std::filesystem::copy_options::recursive);
    std::filesystem::copy_file(std::filesystem::path(EGOMI_VR_TEST_DIR) / "fake-xr.js", dir_ / "web/fake-xr.js");
    config_ = dir_ / "vr.yaml";
    std::ofstream(config_) << "capture_vr:\n  web_dir: " << (dir_ / "web").string() << "\n  state_dir: "
                           << (dir_ / "state").string()
                           << "\n  https:\n    enabled: false\n  http:\n    port: 0\n"
                           << "  drive_by_wire:\n    rate_hz: 60\n    timeout_s: " << kDbwTimeout_s << "\n";
    participant_ = dds::Participant::create(localhost_options(domain_.id(), "vr_browser_test"));
    frame_reader_ = std::make_unique<dds::Reader<msg::VrFrame>>(
        participant_, std::string(dds::topics::kVrFrame), dds::QosProfile::kSensor,
        [this](const msg::VrFrame& f, const dds::SampleMeta&) {
          const std::lock_guard lock(mutex_);
          frames_.push_back({f, monotonic_ns()});
        });
    const auto on_command = [this](std::vector<Command>* out) {
      return [this, out](const msg::GripperCommand& c, const dds::SampleMeta&) {
        const std::lock_guard lock(mutex_);
        out->push_back({c.stamp_ns(), c.closure(), monotonic_ns()});
      };
    };
    left_reader_ = std::make_unique<dds::Reader<msg::GripperCommand>>(
        participant_, dds::topics::gripper_command("left"), dds::QosProfile::kCommand, on_command(&left_));
    right_reader_ = std::make_unique<dds::Reader<msg::GripperCommand>>(
        participant_, dds::topics::gripper_command("right"), dds::QosProfile::kCommand, on_command(&right_));
    health_reader_ = std::make_unique<dds::Reader<msg::Health>>(
        participant_, std::string(dds::topics::kHealth), dds::QosProfile::kSensor,
        [this](const msg::Health& h, const dds::SampleMeta&) {
          if (h.service() != "capture_vr") return;
          const std::lock_guard lock(mutex_);
          health_ = h;
        });
    svc_ = std::make_unique<Process>(project_binary("egomi_vr_svc"),
                                     std::vector<std::string>{"--domain", domain_.str(), "--config", config_.string()});
    ASSERT_TRUE(svc_->wait_for_output("serving http://127.0.0.1:", 20.0)) << svc_->stderr_text();
    std::smatch m;
    const std::string out = svc_->stdout_text();
    ASSERT_TRUE(std::regex_search(out, m, std::regex("serving http://127\\.0\\.0\\.1:([0-9]+)/"))) << out;
    port_ = std::stoi(m[1]);
  }

  void TearDown() override {
    stop_chromium();
    if (svc_) {
      EXPECT_EQ(svc_->terminate(10.0), std::optional<int>(0)) << svc_->stderr_text();
    }
    svc_.reset();
    frame_reader_.reset();
    left_reader_.reset();
    right_reader_.reset();
    health_reader_.reset();
    participant_.reset();
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
    EXPECT_EQ(shm_.added(), std::vector<std::string>{});
  }

  // Headless chromium in its own session (setsid keeps the pid: the child is no group
  // leader), so that its whole process group can be ended by id afterwards.
  void start_chromium(const std::string& url) {
    const std::string profile = (dir_ / "profile").string();
    chromium_ = std::make_unique<Process>(
        "/usr/bin/setsid",
        std::vector<std::string>{kChromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                                 "--no-first-run", "--no-default-browser-check", "--disable-background-networking",
                                 "--disable-component-update", "--disable-sync", "--disable-extensions",
                                 "--disable-background-timer-throttling", "--disable-renderer-backgrounding",
                                 "--disable-backgrounding-occluded-windows", "--no-proxy-server",
                                 "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE 127.0.0.1",
                                 "--enable-unsafe-swiftshader", "--enable-logging=stderr", "--v=0",
                                 "--user-data-dir=" + profile, url},
        std::map<std::string, std::string>{{"HOME", dir_.string()},
                                           {"TMPDIR", dir_.string()},  // its singleton socket folder
                                           {"XDG_CONFIG_HOME", (dir_ / "config").string()},
                                           {"XDG_CACHE_HOME", (dir_ / "cache").string()}});
  }

  // SIGTERM to the whole group (browser, renderer, zygote, utility processes), the browser
  // reaped (SIGKILL after 5 s), then SIGKILL to whatever of the group is left and a bounded
  // wait until none of it runs.
  void stop_chromium() {
    if (!chromium_) return;
    const pid_t group = chromium_->pid();
    ::kill(-group, SIGTERM);
    chromium_->terminate(5.0);
    ::kill(-group, SIGKILL);
    EXPECT_TRUE(wait_until([&] { return !group_running(group); }, 5.0)) << "chromium processes left running";
    chromium_stderr_ = chromium_->stderr_text();
    chromium_.reset();
  }

  // True while a process of process group `group` runs (zombies do not count).
  static bool group_running(pid_t group) {
    for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
      const std::string name = entry.path().filename().string();
      if (name.find_first_not_of("0123456789") != std::string::npos) continue;
      std::ifstream in(entry.path() / "stat");
      std::string stat;
      std::getline(in, stat);  // one line
      const std::size_t close = stat.rfind(')');
      if (close == std::string::npos) continue;
      std::istringstream fields(stat.substr(close + 2));
      char state = 0;
      long ppid = 0;
      long pgrp = 0;
      fields >> state >> ppid >> pgrp;
      if (pgrp == group && state != 'Z' && state != 'X') return true;
    }
    return false;
  }

  std::string chromium_log() { return chromium_ ? chromium_->stderr_text() : chromium_stderr_; }

  uint64_t health_count_prefix(const std::string& prefix) {
    const std::lock_guard lock(mutex_);
    uint64_t n = 0;
    for (const auto& e : health_.errors()) {
      if (e.reason().to_string().rfind(prefix, 0) == 0) n += e.count();
    }
    return n;
  }

  const ShmSnapshot shm_;
  const DomainLease domain_;
  int64_t start_real_ns_ = 0;
  std::filesystem::path dir_;
  std::filesystem::path config_;
  int port_ = 0;
  std::shared_ptr<dds::Participant> participant_;
  std::mutex mutex_;
  std::vector<Received> frames_;
  std::vector<Command> left_;
  std::vector<Command> right_;
  msg::Health health_;
  std::unique_ptr<dds::Reader<msg::VrFrame>> frame_reader_;
  std::unique_ptr<dds::Reader<msg::GripperCommand>> left_reader_;
  std::unique_ptr<dds::Reader<msg::GripperCommand>> right_reader_;
  std::unique_ptr<dds::Reader<msg::Health>> health_reader_;
  std::unique_ptr<Process> svc_;
  std::unique_ptr<Process> chromium_;
  std::string chromium_stderr_;
};

void expect_pose(const msg::Pose& pose, const Eigen::Vector3d& p, const Eigen::Vector4d& q_xyzw, int n,
                 const char* what) {
  EXPECT_NEAR(pose.position_m().x(), p.x(), 1e-9) << what << " n=" << n;
  EXPECT_NEAR(pose.position_m().y(), p.y(), 1e-9) << what << " n=" << n;
  EXPECT_NEAR(pose.position_m().z(), p.z(), 1e-9) << what << " n=" << n;
  EXPECT_NEAR(pose.orientation().x(), q_xyzw[0], 1e-9) << what << " n=" << n;
  EXPECT_NEAR(pose.orientation().y(), q_xyzw[1], 1e-9) << what << " n=" << n;
  EXPECT_NEAR(pose.orientation().z(), q_xyzw[2], 1e-9) << what << " n=" << n;
  EXPECT_NEAR(pose.orientation().w(), q_xyzw[3], 1e-9) << what << " n=" << n;
}

// The fake's OpenXR pose (p, q) in the robot convention, by the closed form of M X M^-1:
// p -> (-z, -x, y), q -> (-qz, -qx, qy, qw).
std::pair<Eigen::Vector3d, Eigen::Vector4d> robot(const Eigen::Vector3d& p, double qx, double qy, double qz, double qw) {
  return {Eigen::Vector3d(-p.z(), -p.x(), p.y()), Eigen::Vector4d(-qz, -qx, qy, qw)};
}

TEST_F(VrBrowser, PosesArriveConvertedAndStampedAndTriggersDriveTheGripper) {
  ASSERT_TRUE(std::filesystem::exists(kChromium))
      << kChromium << " is missing: `./egomi setup` installs Debian's chromium (deploy/debian-packages.txt)";
  start_chromium("http://127.0.0.1:" + std::to_string(port_) + "/?xr=fake&fake_frames=" + std::to_string(kFakeFrames));

  // The fake's last frame carries n = kFakeFrames - 1 in the head position.
  const auto last_n = [this] {
    const std::lock_guard lock(mutex_);
    if (frames_.empty()) return -1;
    return static_cast<int>(std::lround((-frames_.back().frame.X_VH().position_m().y() - 0.1) / 0.001));
  };
  const bool done = wait_until([&] { return last_n() == kFakeFrames - 1 || (chromium_ && !chromium_->running()); }, 90.0);
  ASSERT_TRUE(done && last_n() == kFakeFrames - 1)
      << "frames received: " << frames_.size() << "\n--- egomi_vr_svc:\n" << svc_->stderr_text()
      << "\n--- chromium:\n" << chromium_log();
  // The page is silent now: drive-by-wire must stop within its timeout. Watch a while longer.
  std::this_thread::sleep_for(std::chrono::duration<double>(kDbwTimeout_s + 1.2));
  const std::string log = chromium_log();
  stop_chromium();
  const uint64_t page_rejections = health_count_prefix("page_");

  const std::lock_guard lock(mutex_);
  const int64_t now_real_ns = realtime_ns();
  ASSERT_GE(frames_.size(), static_cast<std::size_t>(kFakeFrames * 0.9)) << "vr/frame is best effort, but on loopback";

  // --- vr/frame: the fake's known poses, converted; seq and stamps. vr/frame is best
  // effort: a sample can arrive after a newer one (Fast DDS moves a writer from UDP to shared
  // memory once discovery completes), so the publisher's order, seq, is what is checked;
  // arrivals out of that order must stay rare.
  std::size_t late_arrivals = 0;
  for (std::size_t i = 1; i < frames_.size(); ++i) late_arrivals += frames_[i].frame.seq() < frames_[i - 1].frame.seq();
  EXPECT_LE(late_arrivals, frames_.size() / 50) << "frames arriving out of order";
  std::stable_sort(frames_.begin(), frames_.end(),
                   [](const Received& a, const Received& b) { return a.frame.seq() < b.frame.seq(); });
  std::map<int64_t, float> left_trigger_at_stamp;
  std::size_t seq_gaps = 0;
  std::vector<double> display_minus_stamp_ms;
  int previous_n = -1;
  for (std::size_t i = 0; i < frames_.size(); ++i) {
    const msg::VrFrame& f = frames_[i].frame;
    const int n = static_cast<int>(std::lround((-f.X_VH().position_m().y() - 0.1) / 0.001));
    ASSERT_GE(n, 0);
    ASSERT_LT(n, kFakeFrames);
    EXPECT_GT(n, previous_n) << "frames out of order";
    previous_n = n;
    if (i > 0) {
      const auto& prev = frames_[i - 1].frame;
      EXPECT_GT(f.seq(), prev.seq());
      if (f.seq() != prev.seq() + 1) ++seq_gaps;
      EXPECT_GE(f.stamp_ns(), prev.stamp_ns());
    }
    EXPECT_TRUE(f.head_tracked());
    EXPECT_TRUE(f.left().tracked());
    EXPECT_TRUE(f.right().tracked());
    const auto [p_head, q_head] = robot(Eigen::Vector3d(0.1 + 0.001 * n, 1.6, -0.2), 0, std::sin(0.15), 0, std::cos(0.15));
    expect_pose(f.X_VH(), p_head, q_head, n, "head");
    const auto [p_left, q_left] = robot(Eigen::Vector3d(-0.2, 1.1, -0.4), std::sin(-0.25), 0, 0, std::cos(-0.25));
    expect_pose(f.left().X_VG(), p_left, q_left, n, "left grip");
    const auto [p_right, q_right] = robot(Eigen::Vector3d(0.2, 1.1, -0.4), 0, 0, std::sin(0.2), std::cos(0.2));
    expect_pose(f.right().X_VG(), p_right, q_right, n, "right grip");
    const double k = (n % 50) / 50.0;
    EXPECT_FLOAT_EQ(f.left().trigger(), static_cast<float>(k)) << n;
    EXPECT_FLOAT_EQ(f.right().trigger(), static_cast<float>(1.0 - k)) << n;
    EXPECT_FLOAT_EQ(f.left().squeeze(), 0.25F);
    EXPECT_FLOAT_EQ(f.right().squeeze(), 0.75F);
    EXPECT_EQ(f.left().buttons(), (k > 0.5 ? 1U : 0U) | (1U << 4)) << n;
    EXPECT_EQ(f.right().buttons(), (1.0 - k > 0.5 ? 1U : 0U) | 2U | (1U << 5)) << n;
    EXPECT_FLOAT_EQ(f.left().thumbstick()[0], 0.5F);
    EXPECT_FLOAT_EQ(f.left().thumbstick()[1], 0.25F);
    // Stamps: the host clock, during this test.
    EXPECT_GE(f.stamp_ns(), start_real_ns_);
    EXPECT_LE(f.stamp_ns(), now_real_ns);
    // The page clock's origin on the host clock is when chromium opened the page.
    EXPECT_GE(f.clock_offset_ns(), start_real_ns_);
    EXPECT_LE(f.clock_offset_ns(), f.stamp_ns());
    display_minus_stamp_ms.push_back(static_cast<double>(f.display_time_ns() - f.stamp_ns()) * 1e-6);
    EXPECT_LT(std::abs(display_minus_stamp_ms.back()), 1000.0);
    left_trigger_at_stamp[f.stamp_ns()] = f.left().trigger();
  }
  EXPECT_LE(seq_gaps, frames_.size() / 20) << "more than 5 % of vr/frame samples lost on loopback";
  // The fake predicts display 20 ms after the frame; the message leaves just after it and
  // arrives within a few ms, so display_time - stamp is a little under 20 ms.
  std::nth_element(display_minus_stamp_ms.begin(), display_minus_stamp_ms.begin() + display_minus_stamp_ms.size() / 2,
                   display_minus_stamp_ms.end());
  const double median_ms = display_minus_stamp_ms[display_minus_stamp_ms.size() / 2];
  EXPECT_GT(median_ms, 5.0);
  EXPECT_LT(median_ms, 21.0);
  RecordProperty("display_minus_stamp_median_ms", std::to_string(median_ms));

  // --- gripper/left/command: the trigger through the dead band, stamped with the trigger
  // sample's stamp, at >= 50 Hz while frames flow, none after the page went silent.
  ASSERT_GT(left_.size(), 0U);
  ASSERT_GT(right_.size(), 0U);
  const auto [first_rx, last_rx] = std::minmax_element(
      frames_.begin(), frames_.end(), [](const Received& a, const Received& b) { return a.rx_mono_ns < b.rx_mono_ns; });
  const int64_t first_frame_rx = first_rx->rx_mono_ns;
  const int64_t last_frame_rx = last_rx->rx_mono_ns;
  std::size_t matched = 0;
  std::size_t in_window = 0;
  const int64_t window_start = first_frame_rx + 500'000'000;
  for (const Command& c : left_) {
    if (c.rx_mono_ns >= window_start && c.rx_mono_ns <= last_frame_rx) ++in_window;
    const auto it = left_trigger_at_stamp.find(c.stamp_ns);
    if (it == left_trigger_at_stamp.end()) continue;
    ++matched;
    EXPECT_NEAR(c.closure, math::closure_from_trigger(it->second), 1e-6);
  }
  const double window_s = static_cast<double>(last_frame_rx - window_start) * 1e-9;
  ASSERT_GT(window_s, 2.0);
  const double rate_hz = static_cast<double>(in_window) / window_s;
  RecordProperty("left_command_rate_hz", std::to_string(rate_hz));
  EXPECT_GE(rate_hz, 50.0) << in_window << " commands in " << window_s << " s";
  EXPECT_GE(matched, left_.size() * 9 / 10) << "commands not stamped with a received frame's stamp";
  const int64_t last_command_rx = left_.back().rx_mono_ns;
  EXPECT_LE(static_cast<double>(last_command_rx - last_frame_rx) * 1e-9, kDbwTimeout_s + 0.2)
      << "drive-by-wire went on commanding after the page went silent";
  EXPECT_EQ(page_rejections, 0U) << "the page sent messages the server rejected";

  // --- the reticle, as the fake read it back from the canvas.
  if (log.find("fake-xr: no webgl") != std::string::npos) {
    RecordProperty("reticle", "not checked: no WebGL in this headless chromium");
    std::printf("note: headless chromium offered no WebGL here; the reticle was not drawn or checked\n");
  } else {
    EXPECT_NE(log.find("fake-xr: reticle ok"), std::string::npos) << log;
    std::smatch reticle;
    if (std::regex_search(log, reticle, std::regex("fake-xr: reticle [^\"]*"))) RecordProperty("reticle", reticle[0]);
  }
}

}  // namespace
}  // namespace egomi::testing
