// The camera service's configuration: defaults, each source kind's keys, and the errors that
// stop start-up (unknown source, unknown topic, two cameras on a topic, a frame too large for
// its topic, a ZED fps above the mode's, unknown keys).
#include <gtest/gtest.h>

#include <string>

#include "capture_svc/camera/camera_config.hpp"
#include "capture_svc/camera/camera_factory.hpp"

namespace egomi::camera {
namespace {

CameraServiceConfig parse(const std::string& yaml) {
  const config::Section s = config::Section::from_string(yaml, "test.yaml", "camera_svc");
  CameraServiceConfig c = parse_camera_service_config(s);
  s.finish();
  return c;
}

std::string error_of(const std::string& yaml) {
  try {
    parse(yaml);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(CameraConfig, WithoutCamerasOneSimulatedHeadCamera) {
  const CameraServiceConfig c = parse("");
  ASSERT_EQ(c.cameras.size(), 1U);
  EXPECT_EQ(c.cameras[0].name, "head");
  EXPECT_EQ(c.cameras[0].topic, "camera/head");
  EXPECT_EQ(c.cameras[0].kind, SourceKind::kSim);
  EXPECT_EQ(c.cameras[0].sim.width_px, 1280);
  EXPECT_EQ(c.cameras[0].sim.height_px, 720);
}

TEST(CameraConfig, ReadsEverySourceKind) {
  const CameraServiceConfig c = parse(R"(
reconnect_min_s: 0.5
reconnect_max_s: 4
cameras:
  head:
    source: zed
    device: /dev/video4
    mode: vga
    eye: left
    fps: 100
  wrist_left:
    source: v4l2
    device: /dev/video0
    width: 640
    height: 480
    fps: 30
    fourcc: MJPG
    encoding: bgr8
  wrist_right:
    source: sim
    width: 320
    height: 240
    seed: 9
    hfov_deg: 70
    mount: {xyz: [0.0, 0.05, 0.0], rpy: [0.0, 0.0, 0.0]}
)");
  EXPECT_EQ(c.grabber.reconnect_min_s, 0.5);
  EXPECT_EQ(c.grabber.reconnect_max_s, 4.0);
  ASSERT_EQ(c.cameras.size(), 3U);
  const CameraConfig& zed = c.cameras[0];
  EXPECT_EQ(zed.kind, SourceKind::kZed);
  EXPECT_EQ(zed.topic, "camera/head");
  EXPECT_EQ(zed.zed_mode->name, "vga");
  EXPECT_EQ(zed.v4l2.width_px, 1344);
  EXPECT_EQ(zed.v4l2.height_px, 376);
  EXPECT_EQ(zed.v4l2.device, "/dev/video4");
  const CameraConfig& wl = c.cameras[1];
  EXPECT_EQ(wl.kind, SourceKind::kV4l2);
  EXPECT_EQ(wl.topic, "camera/wrist_left");
  EXPECT_EQ(wl.v4l2.fourcc, "MJPG");
  EXPECT_EQ(wl.v4l2.format, PixelFormat::kBgr8);
  const CameraConfig& wr = c.cameras[2];
  EXPECT_EQ(wr.kind, SourceKind::kSim);
  EXPECT_EQ(wr.sim_pose, PoseSource::kRightHand);
  EXPECT_EQ(wr.sim.axes, CameraAxes::kOptical);
  EXPECT_EQ(wr.sim.seed, 9U);
  EXPECT_NEAR(wr.sim.X_PM.translation().y(), 0.05, 1e-12);
  for (const CameraConfig& cam : c.cameras) {
    const auto source = make_camera_source(cam, {});
    ASSERT_NE(source, nullptr);
    EXPECT_EQ(source->name(), cam.name);
    EXPECT_EQ(source->kind(), to_string(cam.kind));
  }
}

TEST(CameraConfig, FileSourceNeedsAPath) {
  const CameraServiceConfig c = parse("cameras:\n  head:\n    source: file\n    path: /tmp/a.mp4\n    loop: false\n");
  EXPECT_EQ(c.cameras[0].file.path, "/tmp/a.mp4");
  EXPECT_FALSE(c.cameras[0].file.loop);
  EXPECT_NE(error_of("cameras:\n  head:\n    source: file\n").find("path"), std::string::npos);
}

TEST(CameraConfig, RejectsBadCameras) {
  EXPECT_NE(error_of("cameras:\n  head:\n    source: kinect\n").find("kinect"), std::string::npos);
  EXPECT_NE(error_of("cameras:\n  extra:\n    source: sim\n").find("topic"), std::string::npos)
      << "a camera whose name is not a topic must name its topic";
  EXPECT_NE(error_of("cameras:\n  head:\n    source: sim\n  second:\n    source: sim\n    topic: camera/head\n")
                .find("already publishes"),
            std::string::npos);
  EXPECT_NE(error_of("cameras:\n  wrist_left:\n    source: sim\n    width: 1280\n    height: 720\n")
                .find("more than camera/wrist_left carries"),
            std::string::npos);
  EXPECT_NE(error_of("cameras:\n  head:\n    source: zed\n    mode: 1080p\n").find("more than camera/head"),
            std::string::npos)
      << "a 1080p left eye does not fit ImageHd";
  EXPECT_NE(error_of("cameras:\n  head:\n    source: zed\n    mode: 720p\n    fps: 100\n").find("at most 60"),
            std::string::npos);
  EXPECT_NE(error_of("cameras:\n  head:\n    source: zed\n    mode: 4k\n").find("vga, 720p, 1080p, 2k"),
            std::string::npos);
  EXPECT_NE(error_of("cameras:\n  head:\n    source: sim\n    widht: 640\n").find("widht"), std::string::npos)
      << "unknown keys are errors";
  EXPECT_NE(error_of("cameras: {}\n").find("no camera"), std::string::npos);
}

}  // namespace
}  // namespace egomi::camera
