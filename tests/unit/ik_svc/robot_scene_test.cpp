// RobotScene: the shipped description loads with the right groups, limits and mounts; the
// neck is mounted programmatically; a bad scene fails with the key named.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "ik_svc/robot_scene.hpp"
#include "services/config/config_error.hpp"
#include "tests/support/temp_dir.hpp"

namespace egomi::ik {
namespace {

TEST(RobotSceneTest, ShippedSceneLoadsWithTheFourGroups) {
  const RobotScene scene = RobotScene::load(RobotScene::default_scene_path());
  EXPECT_EQ(scene.left_chain().dof(), 13);
  EXPECT_EQ(scene.right_chain().dof(), 13);
  EXPECT_EQ(scene.neck_chain().dof(), 6);
  EXPECT_EQ(scene.mount_chain().dof(), 6);
  EXPECT_EQ(scene.joint_names("torso"),
            (std::vector<std::string>{"torso_0", "torso_1", "torso_2", "torso_3", "torso_4", "torso_5"}));
  EXPECT_EQ(scene.joint_names("arm_left").front(), "left_arm_0");
  EXPECT_EQ(scene.joint_names("arm_right").back(), "right_arm_6");
  EXPECT_EQ(scene.joint_names("neck").front(), "neck_0");
  ASSERT_EQ(scene.body_lower().size(), 20);
  EXPECT_NEAR(scene.body_lower()[0], -0.261799388, 1e-12);             // torso_0
  EXPECT_NEAR(scene.body_upper()[kLeftArmOffset + 1], 3.141592654, 1e-12);  // left_arm_1
  EXPECT_NEAR(scene.body_upper()[kRightArmOffset + 1], 0.017453293, 1e-12); // right_arm_1
  EXPECT_NEAR(scene.body_velocity()[kRightArmOffset + 4], 6.283185308, 1e-12);
  EXPECT_NEAR(scene.neck_velocity()[0], 3.0, 1e-12);
  EXPECT_TRUE((scene.body_lower().array() < scene.body_upper().array()).all());
}

TEST(RobotSceneTest, NeckBaseFollowsTheTorsoThroughTheMount) {
  const RobotScene scene = RobotScene::load(RobotScene::default_scene_path());
  const Eigen::VectorXd q_torso = Eigen::VectorXd::Zero(6);
  // Zero torso: torso_link_5 is 0.2805 + 0.35 + 0.35 + 0.309426548 above the base; the
  // mount adds (0.022, 0, 0.12).
  const Eigen::Isometry3d X_WN = scene.X_WN(q_torso);
  EXPECT_NEAR(X_WN.translation().x(), 0.022, 1e-12);
  EXPECT_NEAR(X_WN.translation().z(), 0.2805 + 0.35 + 0.35 + 0.309426548 + 0.12, 1e-9);
  // Yawing the torso (torso_5 about z) carries the neck base with it.
  Eigen::VectorXd q_yaw = q_torso;
  q_yaw[5] = 0.5;
  EXPECT_NEAR(scene.X_WN(q_yaw).translation().y(), 0.022 * std::sin(0.5), 1e-9);
  // The camera is X_FC past the flange.
  const Eigen::VectorXd q_neck = Eigen::VectorXd::Constant(6, 0.3);
  const Eigen::Isometry3d X_NF = KinematicChain(*load_urdf(RobotScene::default_scene_path().parent_path() /
                                                          "egomi_yam_neck.urdf"),
                                                "neck_base", "neck_flange")
                                     .forward_kinematics(q_neck);
  const Eigen::Isometry3d X_WC = scene.X_WC(q_torso, q_neck);
  EXPECT_LE(((X_WN * X_NF * pose_from_xyz_rpy({-0.03, 0, -0.03}, {0, 0, M_PI})).matrix() - X_WC.matrix())
                .cwiseAbs().maxCoeff(), 1e-12);
  // The head frame's convention: the optical axis x is the flange's -x (perpendicular to the
  // last joint's axis -z_F), z up in the image is the flange's z.
  const Eigen::Matrix3d R_FC = (X_NF.inverse() * X_WN.inverse() * X_WC).linear();
  EXPECT_LE((R_FC.col(0) + Eigen::Vector3d::UnitX()).norm(), 1e-12);
  EXPECT_LE((R_FC.col(2) - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
}

// A scene file `name` holding `text` beside copies of the shipped URDFs, in `dir`.
std::filesystem::path write_scene(const testing::TempDir& dir, const std::string& name, const std::string& text) {
  for (const char* f : {"egomi_rby1_torso_arms.urdf", "egomi_yam_neck.urdf"}) {
    std::filesystem::copy_file(RobotScene::default_scene_path().parent_path() / f, dir.file(f));
  }
  std::ofstream(dir.file(name)) << text;
  return dir.file(name);
}

std::string shipped_scene_text() {
  std::ifstream in(RobotScene::default_scene_path());
  std::string text, line;
  while (std::getline(in, line)) text += line + "\n";
  return text;
}

TEST(RobotSceneTest, ATypoInTheSceneIsAConfigErrorNamingTheKey) {
  const testing::TempDir dir("egomi-ik-scene");
  std::string text = shipped_scene_text();
  text.replace(text.find("mount_link: "), 12, "mount_lnk: ");
  try {
    RobotScene::load(write_scene(dir, "typo.yaml", text));
    FAIL() << "expected a ConfigError";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("mount_link"), std::string::npos) << e.what();
  }
}

TEST(RobotSceneTest, MountingTheNeckOffTheTorsoIsRejected) {
  const testing::TempDir dir("egomi-ik-scene");
  std::string text = shipped_scene_text();
  text.replace(text.find("mount_link: torso_link_5"), 24, "mount_link: left_arm_link_2");
  EXPECT_THROW(RobotScene::load(write_scene(dir, "arm_mount.yaml", text)), config::ConfigError);
}

TEST(RobotSceneTest, AMissingLinkIsAnError) {
  const testing::TempDir dir("egomi-ik-scene");
  std::string text = shipped_scene_text();
  text.replace(text.find("left_flange_link: left_arm_flange"), 33, "left_flange_link: nowhere");
  EXPECT_THROW(RobotScene::load(write_scene(dir, "missing.yaml", text)), std::invalid_argument);
}

TEST(RobotSceneTest, ANominalPostureOutsideTheLimitsIsAConfigErrorNamingTheJoint) {
  const testing::TempDir dir("egomi-ik-scene");
  std::string text = shipped_scene_text();
  const std::string shipped = "q_nominal_rad: [0.0, 2.2,";
  text.replace(text.find(shipped), shipped.size(), "q_nominal_rad: [0.0, -0.5,");
  try {
    RobotScene::load(write_scene(dir, "nominal.yaml", text));
    FAIL() << "expected a ConfigError";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("q_nominal_rad"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("neck_1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace egomi::ik
