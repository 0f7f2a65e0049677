// SimulatedCamera: renders the procedural tabletop (TabletopScene) from the current pose of
// the frame it is mounted on, so the image follows the head or the wrist as they move.
//
// Pose: pose_provider() returns X_WP, the pose in the world frame W of the frame P the camera
// is mounted on (the head camera pose or a TCP from state/ee), or nullopt before the first
// state, when default_X_WP is used. The camera sits at X_PM (mount offset) on P; its axes
// convention on P is either `body` (x forward, y left, z up: the camera looks along +x, as
// the demo source's head pose) or `optical` (x right, y down, z forward: looks along +z, as a
// TCP whose z points out of the gripper). The pose is sampled at capture (in grab()).
//
// Pacing: frames are due every 1/fps on CLOCK_MONOTONIC (FramePacer). Deterministic: the
// same seed and the same poses give the same pixels, byte for byte.
//
// Threading: see CameraSource. pose_provider is called from the grab thread and must be
// thread-safe with respect to whoever updates the pose.
#pragma once

#include <Eigen/Geometry>

#include <functional>
#include <optional>
#include <string>

#include "capture_svc/camera/camera_source.hpp"
#include "capture_svc/camera/frame_pacer.hpp"
#include "capture_svc/camera/scene_renderer.hpp"
#include "capture_svc/camera/tabletop_scene.hpp"

namespace egomi::camera {

enum class CameraAxes { kBody, kOptical };

using PoseProvider = std::function<std::optional<Eigen::Isometry3d>()>;

struct SimulatedCameraOptions {
  std::string name = "sim";
  int width_px = 640;
  int height_px = 480;
  double fps = 30.0;
  double hfov_rad = 1.5708;  // 90 degrees
  uint64_t seed = 1;
  CameraAxes axes = CameraAxes::kBody;
  Eigen::Isometry3d X_PM = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d default_X_WP = default_head_pose();
  PixelFormat format = PixelFormat::kRgb8;

  // The operator's head at (0.1, 0, 1.45) m looking forward and 45 degrees down at the table
  // (body axes).
  static Eigen::Isometry3d default_head_pose();
};

class SimulatedCamera final : public CameraSource {
 public:
  SimulatedCamera(SimulatedCameraOptions options, PoseProvider pose_provider = {});

  const std::string& name() const override { return options_.name; }
  std::string kind() const override { return "sim"; }
  OpenResult open() override;
  void close() override { open_ = false; }
  bool is_open() const override { return open_; }
  GrabStatus grab() override;
  GrabStatus retrieve(cv::Mat& image) override;
  int width_px() const override { return options_.width_px; }
  int height_px() const override { return options_.height_px; }
  PixelFormat format() const override { return options_.format; }
  double fps() const override { return options_.fps; }

  // Renders one frame from the camera-carrying frame's pose X_WP, without pacing.
  void render(const Eigen::Isometry3d& X_WP, cv::Mat& image) const;
  // The optical camera frame in W for a carrying frame's pose X_WP.
  Eigen::Isometry3d camera_pose(const Eigen::Isometry3d& X_WP) const;

  const TabletopScene& scene() const { return scene_; }
  const SceneRenderer& renderer() const { return renderer_; }

 private:
  SimulatedCameraOptions options_;
  PoseProvider pose_provider_;
  TabletopScene scene_;
  SceneRenderer renderer_;
  FramePacer pacer_;
  bool open_ = false;
  Eigen::Isometry3d X_WP_grabbed_ = Eigen::Isometry3d::Identity();
};

}  // namespace egomi::camera
