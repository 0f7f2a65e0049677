// The camera service's configuration: see camera_config.hpp.
#include "capture_svc/camera/camera_config.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <set>

#include "services/dds/topics.hpp"

namespace egomi::camera {

namespace {

using config::Range;
using config::Section;

PixelFormat parse_format(const std::string& text) {
  if (text == "bgr8") return PixelFormat::kBgr8;
  if (text == "mono8") return PixelFormat::kMono8;
  return PixelFormat::kRgb8;
}

// A pose as {xyz: [m], rpy: [rad]} (URDF convention: R = Rz(yaw) Ry(pitch) Rx(roll)).
Eigen::Isometry3d read_pose(const Section& s, const Eigen::Isometry3d& default_pose) {
  if (s.keys().empty()) return default_pose;
  const auto xyz = s.get<std::array<double, 3>>("xyz", {0.0, 0.0, 0.0}, Range{-10.0, 10.0});
  const auto rpy = s.get<std::array<double, 3>>("rpy", {0.0, 0.0, 0.0}, Range{-7.0, 7.0});
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
  X.linear() = (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return X;
}

// A wrist camera's default carrier: a TCP at the demo's rest position, z pointing forward
// and 35 degrees down at the table.
Eigen::Isometry3d default_wrist_pose(bool left) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.45, left ? 0.25 : -0.25, 0.9);
  X.linear() = Eigen::AngleAxisd(M_PI / 2 + 0.6, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return X;
}

// A wrist camera on the TCP frame P of the demo's convention (z out of the gripper, x down):
// 12 cm behind the TCP and 5 cm above it, image right along -y_P, image down along x_P.
Eigen::Isometry3d default_wrist_mount() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(-0.05, 0.0, -0.12);
  X.linear() = Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return X;
}

void check_size(const Section& c, const CameraConfig& cam, int width_px, int height_px, PixelFormat format,
                const char* key) {
  const std::size_t bytes = static_cast<std::size_t>(width_px) * static_cast<std::size_t>(height_px) *
                            static_cast<std::size_t>(bytes_per_pixel(format));
  const std::size_t max_bytes = topic_max_bytes(cam.topic);
  if (bytes > max_bytes) {
    c.fail(key, "a " + std::to_string(width_px) + "x" + std::to_string(height_px) + " " +
                    std::string(to_string(format)) + " frame is " + std::to_string(bytes) + " bytes, more than " +
                    cam.topic + " carries (" + std::to_string(max_bytes) + ")");
  }
}

CameraConfig read_camera(const Section& c, const std::string& name) {
  CameraConfig cam;
  cam.name = name;
  const std::string default_topic = "camera/" + name;
  const std::vector<std::string> topics{std::string(dds::topics::kCameraHead),
                                        std::string(dds::topics::kCameraWristLeft),
                                        std::string(dds::topics::kCameraWristRight)};
  const bool known_name = topic_max_bytes(default_topic) > 0;
  cam.topic = known_name ? c.one_of("topic", topics, default_topic) : c.require_one_of("topic", topics);
  const bool head = cam.topic == dds::topics::kCameraHead;
  const bool left = cam.topic == dds::topics::kCameraWristLeft;
  const std::string kind = c.require_one_of("source", {"v4l2", "zed", "sim", "file"});
  const PixelFormat format = parse_format(c.one_of("encoding", {"rgb8", "bgr8", "mono8"}, "rgb8"));
  cam.stall_s = c.get<double>("stall_s", 5.0, Range::positive());

  if (kind == "v4l2" || kind == "zed") {
    cam.kind = kind == "v4l2" ? SourceKind::kV4l2 : SourceKind::kZed;
    auto& v = cam.v4l2;
    v.name = name;
    v.device = c.get<std::string>("device", "/dev/video0");
    v.fourcc = c.get<std::string>("fourcc", "");
    if (!v.fourcc.empty() && v.fourcc.size() != 4) c.fail("fourcc", "a FOURCC has 4 characters, e.g. MJPG");
    v.lost_after_failures = c.get<int>("lost_after_failures", 10, Range{1, 1000});
    v.format = format;
    if (cam.kind == SourceKind::kV4l2) {
      v.width_px = c.get<int>("width", head ? 1280 : 640, Range{16, 8192});
      v.height_px = c.get<int>("height", head ? 720 : 480, Range{16, 8192});
      v.fps = c.get<double>("fps", 30.0, Range{1.0, 240.0});
      check_size(c, cam, v.width_px, v.height_px, format, "width");
    } else {
      const std::string mode = c.get<std::string>("mode", "720p");
      cam.zed_mode = ZedSplit::find_mode(mode);
      if (cam.zed_mode == nullptr) c.fail("mode", "unknown ZED mode '" + mode + "'; one of " + ZedSplit::mode_names());
      cam.zed_eye = *ZedSplit::parse_eye(c.one_of("eye", {"left", "right", "both"}, "left"));
      v.fps = c.get<double>("fps", std::min(30.0, cam.zed_mode->max_fps), Range{1.0, 240.0});
      if (v.fps > cam.zed_mode->max_fps) {
        c.fail("fps", "ZED mode " + mode + " runs at most " + std::to_string(static_cast<int>(cam.zed_mode->max_fps)) +
                          " fps");
      }
      v.width_px = cam.zed_mode->sbs_width_px;
      v.height_px = cam.zed_mode->height_px;
      const int eye_w = cam.zed_eye == ZedEye::kBoth ? v.width_px : v.width_px / 2;
      check_size(c, cam, eye_w, v.height_px, format, "mode");
    }
  } else if (kind == "sim") {
    cam.kind = SourceKind::kSim;
    auto& o = cam.sim;
    o.name = name;
    o.format = format;
    o.width_px = c.get<int>("width", head ? 1280 : 640, Range{16, 4096});
    o.height_px = c.get<int>("height", head ? 720 : 480, Range{16, 4096});
    o.fps = c.get<double>("fps", 30.0, Range{1.0, 240.0});
    o.hfov_rad = c.get<double>("hfov_deg", 90.0, Range{10.0, 170.0}) * M_PI / 180.0;
    o.seed = c.get<uint64_t>("seed", 1);
    o.axes = c.one_of("axes", {"body", "optical"}, head ? "body" : "optical") == "body" ? CameraAxes::kBody
                                                                                    : CameraAxes::kOptical;
    const std::string pose = c.one_of("pose", {"head", "left_hand", "right_hand", "fixed"},
                                      head ? "head" : (left ? "left_hand" : "right_hand"));
    cam.sim_pose = pose == "head" ? PoseSource::kHead
                   : pose == "left_hand" ? PoseSource::kLeftHand
                   : pose == "right_hand" ? PoseSource::kRightHand
                                          : PoseSource::kFixed;
    const bool on_hand = cam.sim_pose == PoseSource::kLeftHand || cam.sim_pose == PoseSource::kRightHand;
    o.X_PM = read_pose(c.optional_child("mount"), on_hand ? default_wrist_mount() : Eigen::Isometry3d::Identity());
    const Eigen::Isometry3d fallback =
        cam.sim_pose == PoseSource::kHead || cam.sim_pose == PoseSource::kFixed
            ? SimulatedCameraOptions::default_head_pose()
            : default_wrist_pose(cam.sim_pose == PoseSource::kLeftHand);
    o.default_X_WP = read_pose(c.optional_child("default_pose"), fallback);
    check_size(c, cam, o.width_px, o.height_px, format, "width");
  } else {
    cam.kind = SourceKind::kFile;
    auto& f = cam.file;
    f.name = name;
    f.format = format;
    f.path = c.require<std::string>("path");
    f.loop = c.get<bool>("loop", true);
    f.fps = c.get<double>("fps", 0.0, Range{0.0, 240.0});
  }
  return cam;
}

}  // namespace

std::size_t topic_max_bytes(const std::string& topic) {
  if (topic == dds::topics::kCameraHead) return kImageHdBytes;
  if (topic == dds::topics::kCameraWristLeft || topic == dds::topics::kCameraWristRight) return kImageVgaBytes;
  return 0;
}

std::string to_string(SourceKind kind) {
  switch (kind) {
    case SourceKind::kV4l2: return "v4l2";
    case SourceKind::kZed: return "zed";
    case SourceKind::kSim: return "sim";
    case SourceKind::kFile: return "file";
  }
  return "unknown";
}

CameraServiceConfig parse_camera_service_config(const Section& s) {
  CameraServiceConfig out;
  out.grabber.reconnect_min_s = s.get<double>("reconnect_min_s", 0.2, Range::positive());
  out.grabber.reconnect_max_s = s.get<double>("reconnect_max_s", 5.0, Range::positive());
  if (out.grabber.reconnect_max_s < out.grabber.reconnect_min_s) {
    s.fail("reconnect_max_s", "must not be below reconnect_min_s");
  }
  if (!s.has("cameras")) {
    CameraConfig head;
    head.name = "head";
    head.topic = std::string(dds::topics::kCameraHead);
    head.kind = SourceKind::kSim;
    head.sim.name = "head";
    head.sim.width_px = 1280;
    head.sim.height_px = 720;
    out.cameras.push_back(head);
    return out;
  }
  const Section cameras = s.child("cameras");
  const std::vector<std::string> names = cameras.keys();
  if (names.empty()) s.fail("cameras", "lists no camera");
  std::set<std::string> topics;
  for (const std::string& name : names) {
    const Section c = cameras.child(name);
    CameraConfig cam = read_camera(c, name);
    if (!topics.insert(cam.topic).second) c.fail("topic", "another camera already publishes on " + cam.topic);
    out.cameras.push_back(std::move(cam));
  }
  return out;
}

}  // namespace egomi::camera
