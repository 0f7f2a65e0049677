// egomi_camera_svc as a real process over real DDS (localhost profile, leased domain):
// a simulated head camera publishes camera/head (ImageHd, RGB8) with increasing seq and
// stamps taken at capture, close to reception; before any state/ee it renders its default
// view, and once state/ee turns the head left the side table appears; a V4L2 wrist camera
// with no device does not stop the service but shows on health (message, open_failed);
// SIGTERM stops it with exit 0 and /dev/shm clean.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <thread>
#include <vector>

#include "egomi_msgs/EndEffector.h"
#include "egomi_msgs/Health.h"
#include "egomi_msgs/Image.h"
#include "capture_svc/camera/simulated_camera.hpp"
#include "services/core/clock.hpp"
#include "services/dds/reader.hpp"
#include "services/dds/topics.hpp"
#include "services/dds/writer.hpp"
#include "services/math/ee_vector.hpp"
#include "tests/support/dds_harness.hpp"
#include "tests/support/process.hpp"

namespace egomi::testing {
namespace {

constexpr int kWidth = 320;
constexpr int kHeight = 180;

struct Received {
  int64_t stamp_ns;
  int64_t reception_ns;
  uint32_t seq;
  uint16_t width_px;
  uint16_t height_px;
  uint32_t step_bytes;
  uint8_t encoding;
  int side_table_pixels;
  uint64_t checksum;
};

class CameraSvc : public ::testing::Test {
 protected:
  void SetUp() override {
    config_ = "/tmp/egomi-camera-svc-" + std::to_string(getpid()) + ".yaml";
    std::ofstream(config_) << "camera_svc:\n"
                              "  reconnect_min_s: 0.1\n"
                              "  reconnect_max_s: 0.5\n"
                              "  cameras:\n"
                              "    head:\n"
                              "      source: sim\n"
                              "      width: " << kWidth << "\n"
                              "      height: " << kHeight << "\n"
                              "      fps: 30\n"
                              "    wrist_left:\n"
                              "      source: v4l2\n"
                              "      device: /dev/video-egomi-missing\n";
    participant_ = dds::Participant::create(localhost_options(domain_.id(), "camera_svc_test"));
    image_reader_ = std::make_unique<dds::Reader<msg::ImageHd>>(
        participant_, std::string(dds::topics::kCameraHead), dds::QosProfile::kImage,
        [this](const msg::ImageHd& img, const dds::SampleMeta& meta) {
          Received r{img.stamp_ns(), meta.reception_timestamp_ns, img.seq(), img.width_px(), img.height_px(),
                     img.step_bytes(), img.encoding(), 0, 0};
          const std::size_t bytes = std::min<std::size_t>(static_cast<std::size_t>(img.height_px()) * img.step_bytes(),
                                                          img.data().size());
          for (std::size_t i = 0; i + 2 < bytes; i += 3) {
            const uint8_t red = img.data()[i], green = img.data()[i + 1], blue = img.data()[i + 2];
            if (red > 110 && blue > 110 && green < 60) ++r.side_table_pixels;
            r.checksum = r.checksum * 1099511628211ULL + red + 7U * green + 13U * blue;
          }
          const std::lock_guard lock(mutex_);
          frames_.push_back(r);
        });
    health_reader_ = std::make_unique<dds::Reader<msg::Health>>(
        participant_, std::string(dds::topics::kHealth), dds::QosProfile::kSensor,
        [this](const msg::Health& h, const dds::SampleMeta&) {
          if (h.service() != "camera_svc") return;
          const std::lock_guard lock(mutex_);
          health_ = h;
          ++healths_;
        });
    state_writer_ = std::make_unique<dds::Writer<msg::EeState>>(participant_, std::string(dds::topics::kStateEe),
                                                                 dds::QosProfile::kSensor);
    start_real_ns_ = realtime_ns();
    svc_ = std::make_unique<Process>(project_binary("egomi_camera_svc"),
                                     std::vector<std::string>{"--domain", domain_.str(), "--config", config_});
  }

  void TearDown() override {
    if (svc_) {
      EXPECT_EQ(svc_->terminate(10.0), std::optional<int>(0)) << svc_->stderr_text();
    }
    svc_.reset();
    state_writer_.reset();
    image_reader_.reset();
    health_reader_.reset();
    participant_.reset();
    std::remove(config_.c_str());
    EXPECT_EQ(shm_.added(), std::vector<std::string>{});
  }

  std::vector<Received> frames() {
    const std::lock_guard lock(mutex_);
    return frames_;
  }
  std::size_t frame_count() {
    const std::lock_guard lock(mutex_);
    return frames_.size();
  }

  void publish_head_yaw(double yaw_rad) {
    math::EeSample s;
    s.X_WH = camera::SimulatedCameraOptions::default_head_pose();
    s.X_WH.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() * s.X_WH.linear();
    s.X_WL.translation() = Eigen::Vector3d(0.45, 0.25, 0.9);
    s.X_WR.translation() = Eigen::Vector3d(0.45, -0.25, 0.9);
    const math::EeVector v = math::pack_ee(s);
    msg::EeState m;
    m.stamp_ns(realtime_ns());
    m.seq(state_seq_++);
    m.layout(msg::ROT6D_COLUMNS);
    for (int i = 0; i < math::kEeDim; ++i) m.ee()[static_cast<std::size_t>(i)] = v[i];
    state_writer_->write(m);
  }

  uint64_t health_count(const std::string& reason) {
    const std::lock_guard lock(mutex_);
    for (const auto& e : health_.errors()) {
      if (e.reason() == reason) return e.count();
    }
    return 0;
  }

  const ShmSnapshot shm_;
  const DomainLease domain_;
  std::string config_;
  std::shared_ptr<dds::Participant> participant_;
  std::mutex mutex_;
  std::vector<Received> frames_;
  msg::Health health_;
  uint64_t healths_ = 0;
  uint32_t state_seq_ = 0;
  int64_t start_real_ns_ = 0;
  std::unique_ptr<dds::Reader<msg::ImageHd>> image_reader_;
  std::unique_ptr<dds::Reader<msg::Health>> health_reader_;
  std::unique_ptr<dds::Writer<msg::EeState>> state_writer_;
  std::unique_ptr<Process> svc_;
};

TEST_F(CameraSvc, SimulatedHeadFramesArriveWithSaneStampsAndFollowTheHeadPose) {
  ASSERT_TRUE(wait_until([&] { return frame_count() >= 15; }, 20.0)) << svc_->stderr_text();
  {
    const std::vector<Received> f = frames();
    for (std::size_t i = 0; i < f.size(); ++i) {
      EXPECT_EQ(f[i].width_px, kWidth);
      EXPECT_EQ(f[i].height_px, kHeight);
      EXPECT_EQ(f[i].step_bytes, static_cast<uint32_t>(kWidth * 3));
      EXPECT_EQ(f[i].encoding, msg::kPixelRgb8);
      // Stamped at capture: after the service started, before reception, and not long before.
      EXPECT_GE(f[i].stamp_ns, start_real_ns_);
      EXPECT_LE(f[i].stamp_ns, f[i].reception_ns);
      EXPECT_LT(f[i].reception_ns - f[i].stamp_ns, 200'000'000) << "frame " << i;
      EXPECT_EQ(f[i].side_table_pixels, 0) << "the default view looks at the table ahead";
      if (i > 0) {
        EXPECT_GT(f[i].seq, f[i - 1].seq);
        EXPECT_GT(f[i].stamp_ns, f[i - 1].stamp_ns);
      }
    }
    // Stamps at the configured 30 fps: the span of the first 15 frames is about 14 periods.
    const double span_s = static_cast<double>(f[14].stamp_ns - f[0].stamp_ns) * 1e-9;
    const double seq_span = static_cast<double>(f[14].seq - f[0].seq);
    EXPECT_NEAR(span_s / seq_span, 1.0 / 30.0, 0.01);
  }
  const uint64_t default_checksum = frames().back().checksum;
  // Turn the head left through state/ee: the side table comes into view.
  bool seen_side_table = false;
  for (int i = 0; i < 250 && !seen_side_table; ++i) {
    publish_head_yaw(1.2);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const std::vector<Received> f = frames();
    seen_side_table = f.back().side_table_pixels > 500;
  }
  ASSERT_TRUE(seen_side_table) << svc_->stderr_text();
  EXPECT_NE(frames().back().checksum, default_checksum);
}

TEST_F(CameraSvc, AMissingV4l2CameraShowsOnHealthWithoutStoppingTheService) {
  ASSERT_TRUE(wait_until([&] { return frame_count() >= 5; }, 20.0)) << svc_->stderr_text();
  ASSERT_TRUE(wait_until([&] { return health_count("wrist_left.open_failed") >= 2; }, 10.0));
  {
    const std::lock_guard lock(mutex_);
    EXPECT_NE(std::string(health_.message()).find("wrist_left: opening"), std::string::npos) << health_.message();
    EXPECT_EQ(health_.state(), msg::LIFECYCLE_ACTIVE);
    bool head_loop = false;
    for (const auto& l : health_.loops()) {
      if (l.name() == "camera.head") {
        head_loop = true;
        EXPECT_GT(l.iterations(), 0U);
      }
    }
    EXPECT_TRUE(head_loop);
  }
  EXPECT_EQ(health_count("head.dropped"), 0U);
  EXPECT_TRUE(svc_->running());
  EXPECT_NE(svc_->stderr_text().find("/dev/video-egomi-missing"), std::string::npos);
}

}  // namespace
}  // namespace egomi::testing
