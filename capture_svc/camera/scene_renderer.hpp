// SceneRenderer: draws a TabletopScene through a pinhole camera with OpenCV: every box face
// turned towards the camera is clipped against the near plane, projected and filled as a
// polygon; layers are painted in order and boxes far-to-near within a layer (painter's
// algorithm, exact for the scene's layering, see tabletop_scene.hpp). Faces are shaded by a
// fixed light from above so that the sides of a box differ.
//
// Camera model: optical frame C (x right, y down, z forward), focal length from the
// horizontal field of view, square pixels, principal point at the image centre, no
// distortion. X_WC is the pose of C in the world frame W.
//
// Threading: render() is const and reentrant; one renderer per camera thread is the norm.
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "capture_svc/camera/tabletop_scene.hpp"

namespace egomi::camera {

struct PinholeIntrinsics {
  int width_px = 640;
  int height_px = 480;
  double fx_px = 320.0;
  double fy_px = 320.0;
  double cx_px = 320.0;
  double cy_px = 240.0;

  static PinholeIntrinsics from_hfov(int width_px, int height_px, double hfov_rad);
};

class SceneRenderer {
 public:
  static constexpr double kNearPlaneM = 0.02;

  explicit SceneRenderer(PinholeIntrinsics intrinsics);

  // An RGB image (CV_8UC3, R G B order) of `scene` seen from X_WC (optical frame C in W).
  void render(const TabletopScene& scene, const Eigen::Isometry3d& X_WC, cv::Mat& rgb) const;

  const PinholeIntrinsics& intrinsics() const { return intrinsics_; }

 private:
  PinholeIntrinsics intrinsics_;
  cv::Mat background_rgb_;  // sky gradient, copied under each frame
};

}  // namespace egomi::camera
