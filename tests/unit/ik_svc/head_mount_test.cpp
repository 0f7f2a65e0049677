// The head camera's mount and the nominal posture (docs/ik_svc.md "The neck's mount and
// nominal posture"): at q_nom the camera looks forward and upright, and no link of the robot
// (as capsules around its kinematic skeleton) is inside the ZED 2i's field of view.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "ik_svc/robot_scene.hpp"

namespace egomi::ik {
namespace {

constexpr double kHalfFovHorizontal_rad = 55.0 * M_PI / 180.0;  // ZED 2i: 110 x 70 degrees
constexpr double kHalfFovVertical_rad = 35.0 * M_PI / 180.0;
constexpr double kLinkRadius_m = 0.04;                         // a DM4340 housing's radius

// Origins of the frames from `root` along the chain to each link of `links`, in the chain root.
std::vector<Eigen::Vector3d> skeleton(const urdf::ModelInterface& model, const std::string& root,
                                      const std::vector<std::string>& links, const Eigen::VectorXd& q) {
  std::vector<Eigen::Vector3d> points{Eigen::Vector3d::Zero()};
  for (const std::string& link : links) {
    const KinematicChain chain(model, root, link);
    points.push_back(chain.forward_kinematics(q.head(chain.dof())).translation());
  }
  return points;
}

// Points on capsules of kLinkRadius_m around each segment of `points`, mapped by X.
std::vector<Eigen::Vector3d> capsule_samples(const std::vector<Eigen::Vector3d>& points,
                                             const Eigen::Isometry3d& X) {
  std::vector<Eigen::Vector3d> out;
  const double r = kLinkRadius_m;
  const Eigen::Vector3d offsets[] = {{0, 0, 0}, {r, 0, 0}, {-r, 0, 0}, {0, r, 0},
                                     {0, -r, 0}, {0, 0, r}, {0, 0, -r}};
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    for (int k = 0; k <= 20; ++k) {
      const Eigen::Vector3d p = points[i] + (k / 20.0) * (points[i + 1] - points[i]);
      for (const Eigen::Vector3d& d : offsets) out.push_back(X * (p + d));
    }
  }
  return out;
}

bool in_view(const Eigen::Isometry3d& X_WC, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d p_C = X_WC.inverse() * p_W;
  if (p_C.x() <= 0.0) return false;
  return std::abs(std::atan2(p_C.y(), p_C.x())) < kHalfFovHorizontal_rad &&
         std::abs(std::atan2(p_C.z(), p_C.x())) < kHalfFovVertical_rad;
}

TEST(HeadMountTest, AtTheNominalPostureTheCameraLooksForwardAndUpright) {
  const RobotScene scene = RobotScene::load(RobotScene::default_scene_path());
  const Eigen::Isometry3d X_WC = scene.X_WC(scene.body_nominal().head<kTorsoDof>(), scene.neck_nominal());
  const Eigen::Matrix3d R = X_WC.linear();
  EXPECT_LT(std::acos(std::clamp(R.col(0).dot(Eigen::Vector3d::UnitX()), -1.0, 1.0)), 1.0 * M_PI / 180.0)
      << "optical axis " << R.col(0).transpose();
  EXPECT_LT(std::acos(std::clamp(R.col(2).dot(Eigen::Vector3d::UnitZ()), -1.0, 1.0)), 1.0 * M_PI / 180.0)
      << "image up " << R.col(2).transpose();
  // Above the torso and in front of it, at about an operator's eye height.
  EXPECT_GT(X_WC.translation().x(), 0.2);
  EXPECT_GT(X_WC.translation().z(), 1.3);
}

TEST(HeadMountTest, AtTheNominalPostureNoLinkOfTheRobotIsInTheCamerasView) {
  const RobotScene scene = RobotScene::load(RobotScene::default_scene_path());
  const Eigen::VectorXd q_body = scene.body_nominal();
  const Eigen::VectorXd q_torso = q_body.head<kTorsoDof>();
  const Eigen::Isometry3d X_WC = scene.X_WC(q_torso, scene.neck_nominal());
  std::vector<Eigen::Vector3d> samples_W;
  const auto add = [&](const std::vector<Eigen::Vector3d>& s) { samples_W.insert(samples_W.end(), s.begin(), s.end()); };
  // The neck up to neck_link_4; neck_link_5 and the flange carry the camera itself.
  add(capsule_samples(skeleton(scene.neck_model(), "neck_base",
                               {"neck_link_0", "neck_link_1", "neck_link_2", "neck_link_3", "neck_link_4"},
                               scene.neck_nominal()),
                      scene.X_WN(q_torso)));
  // Torso and both arms down to the TCPs.
  for (const bool left : {true, false}) {
    const std::string side = left ? "left" : "right";
    std::vector<std::string> links;
    for (int i = 0; i <= 5; ++i) links.push_back("torso_link_" + std::to_string(i));
    for (int i = 0; i <= 6; ++i) links.push_back(side + "_arm_link_" + std::to_string(i));
    links.push_back(side + "_arm_flange");
    std::vector<Eigen::Vector3d> points = skeleton(scene.body_model(), "base", links, RobotScene::side_q(q_body, left));
    points.push_back((left ? scene.X_WL(q_body) : scene.X_WR(q_body)).translation());
    add(capsule_samples(points, Eigen::Isometry3d::Identity()));
  }
  ASSERT_GT(samples_W.size(), 500u);
  for (const Eigen::Vector3d& p_W : samples_W) {
    EXPECT_FALSE(in_view(X_WC, p_W)) << "robot point " << p_W.transpose() << " is in view, at "
                                     << (X_WC.inverse() * p_W).transpose() << " in the camera frame";
  }
}

}  // namespace
}  // namespace egomi::ik
