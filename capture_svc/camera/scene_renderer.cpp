// SceneRenderer: see scene_renderer.hpp.
#include "capture_svc/camera/scene_renderer.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace egomi::camera {

namespace {

constexpr int kSubpixelShift = 2;  // fillConvexPoly fixed point: 1/4 pixel

// Corner index bits: bit 0 x+, bit 1 y+, bit 2 z+. Each face lists its corners in a cycle.
struct FaceDef {
  std::array<int, 4> corners;
  Eigen::Vector3d normal_B;
};
const std::array<FaceDef, 6> kFaces{{
    {{1, 3, 7, 5}, Eigen::Vector3d::UnitX()},
    {{0, 4, 6, 2}, -Eigen::Vector3d::UnitX()},
    {{2, 6, 7, 3}, Eigen::Vector3d::UnitY()},
    {{0, 1, 5, 4}, -Eigen::Vector3d::UnitY()},
    {{4, 5, 7, 6}, Eigen::Vector3d::UnitZ()},
    {{0, 2, 3, 1}, -Eigen::Vector3d::UnitZ()},
}};

// Sutherland-Hodgman against the plane z = near in the camera frame.
std::vector<Eigen::Vector3d> clip_near(const std::vector<Eigen::Vector3d>& polygon_C, double near_m) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(polygon_C.size() + 2);
  for (std::size_t i = 0; i < polygon_C.size(); ++i) {
    const Eigen::Vector3d& a = polygon_C[i];
    const Eigen::Vector3d& b = polygon_C[(i + 1) % polygon_C.size()];
    const bool a_in = a.z() >= near_m;
    const bool b_in = b.z() >= near_m;
    if (a_in) out.push_back(a);
    if (a_in != b_in) {
      const double t = (near_m - a.z()) / (b.z() - a.z());
      out.push_back(a + t * (b - a));
    }
  }
  return out;
}

}  // namespace

PinholeIntrinsics PinholeIntrinsics::from_hfov(int width_px, int height_px, double hfov_rad) {
  PinholeIntrinsics k;
  k.width_px = width_px;
  k.height_px = height_px;
  k.fx_px = 0.5 * width_px / std::tan(0.5 * hfov_rad);
  k.fy_px = k.fx_px;
  k.cx_px = 0.5 * width_px;
  k.cy_px = 0.5 * height_px;
  return k;
}

SceneRenderer::SceneRenderer(PinholeIntrinsics intrinsics)
    : intrinsics_(intrinsics), background_rgb_(intrinsics.height_px, intrinsics.width_px, CV_8UC3) {
  for (int v = 0; v < background_rgb_.rows; ++v) {
    const double t = static_cast<double>(v) / std::max(1, background_rgb_.rows - 1);
    const cv::Vec3b c(static_cast<uint8_t>(120 + 60 * t), static_cast<uint8_t>(150 + 50 * t),
                      static_cast<uint8_t>(200 + 30 * t));
    background_rgb_.row(v).setTo(cv::Scalar(c[0], c[1], c[2]));
  }
}

void SceneRenderer::render(const TabletopScene& scene, const Eigen::Isometry3d& X_WC, cv::Mat& rgb) const {
  background_rgb_.copyTo(rgb);
  const Eigen::Isometry3d X_CW = X_WC.inverse();
  const Eigen::Vector3d p_WC = X_WC.translation();
  const Eigen::Vector3d light_W = Eigen::Vector3d(0.3, 0.2, 1.0).normalized();

  // Paint order: layer, then far to near by the distance of the box centre.
  std::vector<const SceneBox*> order;
  order.reserve(scene.boxes().size());
  for (const SceneBox& b : scene.boxes()) order.push_back(&b);
  std::stable_sort(order.begin(), order.end(), [&](const SceneBox* a, const SceneBox* b) {
    if (a->layer != b->layer) return a->layer < b->layer;
    return (a->p_WB - p_WC).squaredNorm() > (b->p_WB - p_WC).squaredNorm();
  });

  const double scale = static_cast<double>(1 << kSubpixelShift);
  std::vector<Eigen::Vector3d> polygon_C(4);
  std::vector<cv::Point> pixels;
  for (const SceneBox* b : order) {
    const Eigen::Matrix3d R_WB = Eigen::AngleAxisd(b->yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    std::array<Eigen::Vector3d, 8> corners_W;
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d local(((i & 1) ? 0.5 : -0.5) * b->size_m.x(), ((i & 2) ? 0.5 : -0.5) * b->size_m.y(),
                                  ((i & 4) ? 0.5 : -0.5) * b->size_m.z());
      corners_W[static_cast<std::size_t>(i)] = b->p_WB + R_WB * local;
    }
    for (const FaceDef& f : kFaces) {
      const Eigen::Vector3d n_W = R_WB * f.normal_B;
      const Eigen::Vector3d centre_W = b->p_WB + R_WB * (0.5 * b->size_m.cwiseProduct(f.normal_B));
      if (n_W.dot(centre_W - p_WC) >= 0.0) continue;  // faces away from the camera
      for (std::size_t k = 0; k < 4; ++k) {
        polygon_C[k] = X_CW * corners_W[static_cast<std::size_t>(f.corners[k])];
      }
      const std::vector<Eigen::Vector3d> clipped = clip_near(polygon_C, kNearPlaneM);
      if (clipped.size() < 3) continue;
      pixels.clear();
      for (const Eigen::Vector3d& q : clipped) {
        const double u = intrinsics_.fx_px * q.x() / q.z() + intrinsics_.cx_px;
        const double v = intrinsics_.fy_px * q.y() / q.z() + intrinsics_.cy_px;
        pixels.emplace_back(static_cast<int>(std::lround(std::clamp(u, -1e6, 1e6) * scale)),
                            static_cast<int>(std::lround(std::clamp(v, -1e6, 1e6) * scale)));
      }
      const double shade = 0.6 + 0.4 * std::max(0.0, n_W.dot(light_W));
      const cv::Scalar colour(std::round(b->rgb[0] * shade), std::round(b->rgb[1] * shade),
                              std::round(b->rgb[2] * shade));
      cv::fillConvexPoly(rgb, pixels, colour, cv::LINE_8, kSubpixelShift);
    }
  }
}

}  // namespace egomi::camera
