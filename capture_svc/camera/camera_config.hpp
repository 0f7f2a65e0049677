// The camera service's configuration (its section of the deployment YAML), read strictly:
// which cameras exist, the topic each publishes on, its source kind and that source's
// parameters. Keys and defaults are documented in capture_svc/camera/README.md.
//
// Throws config::ConfigError (file, line, key, expected and found value) on bad values: an
// unknown source kind or topic, two cameras on one topic, a frame larger than the topic's
// size class (ImageHd for camera/head, ImageVga for the wrists), a ZED fps above the mode's.
// Start-up only, one thread.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "capture_svc/camera/camera_grabber.hpp"
#include "capture_svc/camera/file_camera.hpp"
#include "capture_svc/camera/simulated_camera.hpp"
#include "capture_svc/camera/v4l2_camera.hpp"
#include "capture_svc/camera/zed_split.hpp"
#include "services/config/section.hpp"

namespace egomi::camera {

// Bytes of the two image size classes (Image.idl's kImageHdMaxBytes, kImageVgaMaxBytes; the
// service asserts they agree with the generated constants).
inline constexpr std::size_t kImageHdBytes = 2764800;
inline constexpr std::size_t kImageVgaBytes = 921600;

enum class SourceKind { kV4l2, kZed, kSim, kFile };
// Which pose of state/ee carries a simulated camera.
enum class PoseSource { kHead, kLeftHand, kRightHand, kFixed };

struct CameraConfig {
  std::string name;
  std::string topic;                 // camera/head, camera/wrist_left or camera/wrist_right
  SourceKind kind = SourceKind::kSim;
  double stall_s = 5.0;              // health: no frame for this long stops the watchdog pings
  V4l2Options v4l2;                  // v4l2, and the ZED's side-by-side device
  const ZedMode* zed_mode = nullptr;
  ZedEye zed_eye = ZedEye::kLeft;
  SimulatedCameraOptions sim;
  PoseSource sim_pose = PoseSource::kHead;
  FileCameraOptions file;
};

struct CameraServiceConfig {
  GrabberOptions grabber;
  std::vector<CameraConfig> cameras;
};

// Reads the whole section. Without a `cameras` key: one simulated head camera on camera/head.
CameraServiceConfig parse_camera_service_config(const config::Section& section);

// Bytes of the topic's size class: kImageHdMaxBytes for camera/head, kImageVgaMaxBytes for
// the wrists, 0 for anything else.
std::size_t topic_max_bytes(const std::string& topic);

std::string to_string(SourceKind kind);

}  // namespace egomi::camera
