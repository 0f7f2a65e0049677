// SimulatedCamera: see simulated_camera.hpp.
#include "capture_svc/camera/simulated_camera.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>

namespace egomi::camera {

namespace {

// Optical axes (x right, y down, z forward) expressed in body axes (x forward, y left, z up).
Eigen::Matrix3d R_BodyOptical() {
  Eigen::Matrix3d R;
  R.col(0) = -Eigen::Vector3d::UnitY();
  R.col(1) = -Eigen::Vector3d::UnitZ();
  R.col(2) = Eigen::Vector3d::UnitX();
  return R;
}

bool finite(const Eigen::Isometry3d& X) { return X.matrix().allFinite(); }

}  // namespace

Eigen::Isometry3d SimulatedCameraOptions::default_head_pose() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.1, 0.0, 1.45);
  // Pitch down: a positive rotation about the body's y (left) axis tips x (forward) down.
  X.linear() = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return X;
}

SimulatedCamera::SimulatedCamera(SimulatedCameraOptions options, PoseProvider pose_provider)
    : options_(std::move(options)),
      pose_provider_(std::move(pose_provider)),
      scene_(TabletopScene::make_default(options_.seed)),
      renderer_(PinholeIntrinsics::from_hfov(options_.width_px, options_.height_px, options_.hfov_rad)),
      pacer_(options_.fps) {}

OpenResult SimulatedCamera::open() {
  open_ = true;
  pacer_.restart();
  return OpenResult::success();
}

Eigen::Isometry3d SimulatedCamera::camera_pose(const Eigen::Isometry3d& X_WP) const {
  Eigen::Isometry3d X_WC = X_WP * options_.X_PM;
  if (options_.axes == CameraAxes::kBody) X_WC.linear() = X_WC.linear() * R_BodyOptical();
  return X_WC;
}

GrabStatus SimulatedCamera::grab() {
  if (!open_) return GrabStatus::kLost;
  pacer_.wait();
  std::optional<Eigen::Isometry3d> X_WP;
  if (pose_provider_) X_WP = pose_provider_();
  X_WP_grabbed_ = (X_WP && finite(*X_WP)) ? *X_WP : options_.default_X_WP;
  return GrabStatus::kFrame;
}

GrabStatus SimulatedCamera::retrieve(cv::Mat& image) {
  render(X_WP_grabbed_, image);
  return GrabStatus::kFrame;
}

void SimulatedCamera::render(const Eigen::Isometry3d& X_WP, cv::Mat& image) const {
  switch (options_.format) {
    case PixelFormat::kRgb8: renderer_.render(scene_, camera_pose(X_WP), image); break;
    case PixelFormat::kBgr8: {
      cv::Mat rgb;
      renderer_.render(scene_, camera_pose(X_WP), rgb);
      cv::cvtColor(rgb, image, cv::COLOR_RGB2BGR);
      break;
    }
    case PixelFormat::kMono8: {
      cv::Mat rgb;
      renderer_.render(scene_, camera_pose(X_WP), rgb);
      cv::cvtColor(rgb, image, cv::COLOR_RGB2GRAY);
      break;
    }
  }
}

}  // namespace egomi::camera
