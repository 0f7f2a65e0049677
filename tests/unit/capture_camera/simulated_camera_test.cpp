// SimulatedCamera: the procedural tabletop renders non-empty, deterministic images; the
// image follows the carrying frame's pose (turning the head left brings the magenta side
// table into view); the pose callback is used when it has a pose and the default otherwise.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <cmath>
#include <optional>
#include <set>

#include "capture_svc/camera/camera_grabber.hpp"
#include "capture_svc/camera/simulated_camera.hpp"
#include "capture_svc/camera/tabletop_scene.hpp"

namespace egomi::camera {
namespace {

SimulatedCameraOptions small_options(uint64_t seed = 1) {
  SimulatedCameraOptions o;
  o.name = "head";
  o.width_px = 320;
  o.height_px = 180;
  o.fps = 100.0;
  o.seed = seed;
  return o;
}

// The head at its default position, pitched 45 degrees down, turned left by yaw_rad.
Eigen::Isometry3d head_pose(double yaw_rad) {
  Eigen::Isometry3d X = SimulatedCameraOptions::default_head_pose();
  X.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() * X.linear();
  return X;
}

// Pixels of the side table's top (magenta, shaded by at most 40 %).
int side_table_pixels(const cv::Mat& rgb) {
  int n = 0;
  for (int v = 0; v < rgb.rows; ++v) {
    for (int u = 0; u < rgb.cols; ++u) {
      const cv::Vec3b p = rgb.at<cv::Vec3b>(v, u);
      if (p[0] > 110 && p[2] > 110 && p[1] < 60) ++n;
    }
  }
  return n;
}

int distinct_colours(const cv::Mat& rgb) {
  std::set<uint32_t> colours;
  for (int v = 0; v < rgb.rows; v += 2) {
    for (int u = 0; u < rgb.cols; u += 2) {
      const cv::Vec3b p = rgb.at<cv::Vec3b>(v, u);
      colours.insert((static_cast<uint32_t>(p[0]) << 16) | (static_cast<uint32_t>(p[1]) << 8) | p[2]);
    }
  }
  return static_cast<int>(colours.size());
}

TEST(SimulatedCamera, RendersANonEmptyTabletopImage) {
  SimulatedCamera cam(small_options());
  cv::Mat rgb;
  cam.render(head_pose(0.0), rgb);
  ASSERT_EQ(rgb.type(), CV_8UC3);
  ASSERT_EQ(rgb.cols, 320);
  ASSERT_EQ(rgb.rows, 180);
  // Table, bins, cans, floor and wall: many colours, not a blank frame.
  EXPECT_GT(distinct_colours(rgb), 8);
  cv::Scalar mean, stddev;
  cv::meanStdDev(rgb, mean, stddev);
  EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 30.0);
  // The red can is on the table in front of the operator.
  int red = 0;
  for (int v = 0; v < rgb.rows; ++v) {
    for (int u = 0; u < rgb.cols; ++u) {
      const cv::Vec3b p = rgb.at<cv::Vec3b>(v, u);
      if (p[0] > 150 && p[1] < 50 && p[2] < 50) ++red;
    }
  }
  EXPECT_GT(red, 20);
}

TEST(SimulatedCamera, IsDeterministicPerSeed) {
  SimulatedCamera a(small_options(7));
  SimulatedCamera b(small_options(7));
  SimulatedCamera c(small_options(8));
  cv::Mat ia, ib, ic;
  a.render(head_pose(0.1), ia);
  b.render(head_pose(0.1), ib);
  c.render(head_pose(0.1), ic);
  EXPECT_EQ(cv::norm(ia, ib, cv::NORM_L1), 0.0);
  EXPECT_GT(cv::norm(ia, ic, cv::NORM_L1), 0.0) << "another seed moves the cans";
}

TEST(SimulatedCamera, TurningTheHeadLeftShowsTheSideTable) {
  SimulatedCamera cam(small_options());
  cv::Mat ahead, left;
  cam.render(head_pose(0.0), ahead);
  cam.render(head_pose(1.2), left);
  EXPECT_EQ(side_table_pixels(ahead), 0);
  EXPECT_GT(side_table_pixels(left), 500);
  cv::Mat diff;
  cv::absdiff(ahead, left, diff);
  EXPECT_GT(cv::countNonZero(diff.reshape(1)), 320 * 180);  // most of the image changed
}

TEST(SimulatedCamera, GrabUsesThePoseCallbackAndTheDefaultBeforeTheFirstPose) {
  std::optional<Eigen::Isometry3d> pose;
  SimulatedCamera cam(small_options(), [&pose] { return pose; });
  ASSERT_TRUE(cam.open().ok());
  CameraFrame first, second;
  ASSERT_EQ(CameraGrabber::capture(cam, 0, first), GrabStatus::kFrame);
  cv::Mat expected_default;
  cam.render(SimulatedCameraOptions::default_head_pose(), expected_default);
  EXPECT_EQ(cv::norm(first.image, expected_default, cv::NORM_L1), 0.0);
  pose = head_pose(1.2);
  ASSERT_EQ(CameraGrabber::capture(cam, 1, second), GrabStatus::kFrame);
  EXPECT_GT(side_table_pixels(second.image), 500);
  // A non-finite pose falls back to the default instead of drawing garbage.
  pose = Eigen::Isometry3d::Identity();
  pose->translation().x() = std::nan("");
  CameraFrame third;
  ASSERT_EQ(CameraGrabber::capture(cam, 2, third), GrabStatus::kFrame);
  EXPECT_EQ(cv::norm(third.image, expected_default, cv::NORM_L1), 0.0);
}

TEST(SimulatedCamera, WristCameraWithOpticalAxesSeesTheTable) {
  SimulatedCameraOptions o = small_options();
  o.axes = CameraAxes::kOptical;
  SimulatedCamera cam(o);
  // A TCP above the table, z (the optical axis) pointing straight down.
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
  X_WT.translation() = Eigen::Vector3d(0.6, 0.0, 1.1);
  X_WT.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  cv::Mat rgb;
  cam.render(X_WT, rgb);
  // Looking straight down at the table top: the image centre is table (brown) or an object.
  const cv::Vec3b centre = rgb.at<cv::Vec3b>(90, 160);
  EXPECT_FALSE(centre[2] > centre[0] && centre[2] > 190) << "centre looks like sky";
  EXPECT_GT(distinct_colours(rgb), 4);
}

TEST(SimulatedCamera, CameraInsideABoxOrFacingAwayDoesNotCrash) {
  SimulatedCamera cam(small_options());
  cv::Mat rgb;
  Eigen::Isometry3d inside = Eigen::Isometry3d::Identity();
  inside.translation() = Eigen::Vector3d(0.7, 0.0, 0.74);  // in the table top
  cam.render(inside, rgb);
  EXPECT_EQ(rgb.cols, 320);
  Eigen::Isometry3d backwards = head_pose(M_PI);
  cam.render(backwards, rgb);
  EXPECT_EQ(rgb.rows, 180);
}

TEST(SimulatedCamera, GrabsArePacedAtTheConfiguredRate) {
  SimulatedCameraOptions o = small_options();
  o.fps = 50.0;
  SimulatedCamera cam(o);
  ASSERT_TRUE(cam.open().ok());
  CameraFrame f;
  ASSERT_EQ(CameraGrabber::capture(cam, 0, f), GrabStatus::kFrame);
  const int64_t t0 = f.stamp_mono_ns;
  for (uint32_t i = 1; i <= 10; ++i) ASSERT_EQ(CameraGrabber::capture(cam, i, f), GrabStatus::kFrame);
  // Ten periods of 20 ms at least: the pacer never lets frames come faster (its schedule
  // itself is checked on a stepped clock in frame_pacer_test.cpp). A loaded machine only
  // makes them later, so the upper bound is a sanity bound in seconds.
  const double elapsed_s = static_cast<double>(f.stamp_mono_ns - t0) * 1e-9;
  EXPECT_GE(elapsed_s, 0.195);
  EXPECT_LT(elapsed_s, 5.0);
}

}  // namespace
}  // namespace egomi::camera
