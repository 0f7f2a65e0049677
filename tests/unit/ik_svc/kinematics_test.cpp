// Kinematics: FK and the analytic geometric Jacobian of every chain of the project's robot
// description and of the reference URDFs (../shared/robots), against central finite
// differences and against KDL on random configurations within the limits (fixed seeds).
#include <gtest/gtest.h>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include <urdf_parser/urdf_parser.h>

#include <random>

#include "ik_svc/kinematic_chain.hpp"
#include "ik_svc/robot_scene.hpp"
#include "services/math/se3.hpp"
#include "tests/unit/ik_svc/kdl_reference.hpp"

namespace egomi::ik {
namespace {

using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

Eigen::VectorXd random_q(const KinematicChain& chain, std::mt19937& rng) {
  Eigen::VectorXd q(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    const ChainJoint& j = chain.joints()[static_cast<std::size_t>(i)];
    const double lo = std::isfinite(j.lower) ? j.lower : -M_PI;
    const double hi = std::isfinite(j.upper) ? j.upper : M_PI;
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

// Checks chain against finite differences and KDL on `count` random configurations.
void check_chain(const urdf::ModelInterface& model, const std::string& root, const std::string& tip,
                 const Eigen::Isometry3d& X_tip, uint32_t seed, int count = 500) {
  SCOPED_TRACE("chain " + root + " -> " + tip + ", seed " + std::to_string(seed));
  const KinematicChain chain(model, root, tip, X_tip);
  const KDL::Chain kdl = testing::kdl_chain(model, root, tip, X_tip);
  ASSERT_EQ(static_cast<int>(kdl.getNrOfJoints()), chain.dof());
  KDL::ChainFkSolverPos_recursive kdl_fk(kdl);
  KDL::ChainJntToJacSolver kdl_jac(kdl);
  std::mt19937 rng(seed);
  double worst_fk = 0.0, worst_jac = 0.0, worst_fd = 0.0;
  for (int trial = 0; trial < count; ++trial) {
    const Eigen::VectorXd q = random_q(chain, rng);
    Eigen::Isometry3d X;
    Jacobian J(6, chain.dof());
    chain.forward_kinematics_and_jacobian(q, X, J);
    EXPECT_LE((X.matrix() - chain.forward_kinematics(q).matrix()).cwiseAbs().maxCoeff(), 1e-15);

    KDL::JntArray qk(static_cast<unsigned>(chain.dof()));
    for (int i = 0; i < chain.dof(); ++i) qk(static_cast<unsigned>(i)) = q[i];
    KDL::Frame F;
    ASSERT_GE(kdl_fk.JntToCart(qk, F), 0);
    worst_fk = std::max(worst_fk, (X.matrix() - testing::to_eigen(F).matrix()).cwiseAbs().maxCoeff());
    KDL::Jacobian Jk(static_cast<unsigned>(chain.dof()));
    ASSERT_GE(kdl_jac.JntToJac(qk, Jk), 0);
    for (int c = 0; c < chain.dof(); ++c) {
      for (int r = 0; r < 3; ++r) {  // KDL: [v; w]; ours: [w; v]
        worst_jac = std::max(worst_jac, std::abs(J(r, c) - Jk(static_cast<unsigned>(r + 3), static_cast<unsigned>(c))));
        worst_jac = std::max(worst_jac, std::abs(J(r + 3, c) - Jk(static_cast<unsigned>(r), static_cast<unsigned>(c))));
      }
    }
    // Central differences: w from log(R(q+h) R(q-h)^T) / 2h, v from the positions.
    const double h = 1e-6;
    for (int c = 0; c < chain.dof(); ++c) {
      Eigen::VectorXd qp = q, qm = q;
      qp[c] += h;
      qm[c] -= h;
      const Eigen::Isometry3d Xp = chain.forward_kinematics(qp), Xm = chain.forward_kinematics(qm);
      Eigen::Matrix<double, 6, 1> fd;
      fd.head<3>() = math::log_so3(Xp.linear() * Xm.linear().transpose()) / (2 * h);
      fd.tail<3>() = (Xp.translation() - Xm.translation()) / (2 * h);
      worst_fd = std::max(worst_fd, (fd - J.col(c)).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LE(worst_fk, 1e-9) << "FK vs KDL";
  EXPECT_LE(worst_jac, 1e-9) << "Jacobian vs KDL";
  EXPECT_LE(worst_fd, 1e-7) << "Jacobian vs central differences (h = 1e-6)";
}

std::string scene_dir() { return RobotScene::default_scene_path().parent_path().string(); }

TEST(KinematicsTest, OwnBodyChainsMatchKdlAndFiniteDifferences) {
  const auto model = load_urdf(scene_dir() + "/egomi_rby1_torso_arms.urdf");
  const Eigen::Isometry3d X_FT = pose_from_xyz_rpy({0.01, -0.02, -0.17}, {0.1, -0.2, 0.3});
  check_chain(*model, "base", "left_arm_flange", X_FT, 11);
  check_chain(*model, "base", "right_arm_flange", X_FT, 12);
  check_chain(*model, "torso_link_5", "right_arm_flange", Eigen::Isometry3d::Identity(), 13);
}

TEST(KinematicsTest, OwnNeckChainMatchesKdlAndFiniteDifferences) {
  const auto model = load_urdf(scene_dir() + "/egomi_yam_neck.urdf");
  check_chain(*model, "neck_base", "neck_flange", pose_from_xyz_rpy({0.0, 0.01, 0.03}, {0.2, 0.0, -0.1}), 21);
}

TEST(KinematicsTest, PrismaticAndContinuousJointsMatchKdl) {
  const char* urdf = R"(<robot name="mixed">
    <link name="a"/><link name="b"/><link name="c"/><link name="d"/><link name="e"/>
    <joint name="j1" type="continuous"><parent link="a"/><child link="b"/>
      <origin xyz="0.1 0 0.2" rpy="0.3 0 0"/><axis xyz="0 0 1"/></joint>
    <joint name="j2" type="prismatic"><parent link="b"/><child link="c"/>
      <origin xyz="0 0.2 0" rpy="0 0.4 0"/><axis xyz="1 1 0"/>
      <limit lower="-0.3" upper="0.3" velocity="1" effort="1"/></joint>
    <joint name="j3" type="fixed"><parent link="c"/><child link="d"/>
      <origin xyz="0 0 0.1" rpy="0 0 0.5"/></joint>
    <joint name="j4" type="revolute"><parent link="d"/><child link="e"/>
      <origin xyz="0.05 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
      <limit lower="-2" upper="2" velocity="1" effort="1"/></joint></robot>)";
  const auto model = urdf::parseURDF(urdf);
  ASSERT_TRUE(model);
  const KinematicChain chain(*model, "a", "e");
  EXPECT_EQ(chain.dof(), 3);
  EXPECT_EQ(chain.joints()[0].type, JointType::kContinuous);
  EXPECT_EQ(chain.joints()[1].type, JointType::kPrismatic);
  check_chain(*model, "a", "e", pose_from_xyz_rpy({0, 0, 0.05}, {0, 0, 0}), 31);
}

TEST(KinematicsTest, DisconnectedOrMissingLinksThrow) {
  const auto model = load_urdf(scene_dir() + "/egomi_rby1_torso_arms.urdf");
  EXPECT_THROW(KinematicChain(*model, "base", "no_such_link"), std::invalid_argument);
  EXPECT_THROW(KinematicChain(*model, "left_arm_flange", "right_arm_flange"), std::invalid_argument);
}

TEST(KinematicsTest, ReferenceRby1LoadsAndMatchesKdl) {
  const std::string path = testing::shared_robot("rby1/rby1a_model_v1.2_effortfix.urdf");
  if (path.empty()) GTEST_SKIP() << "../shared/robots/rby1 is absent: reference URDF check skipped";
  const auto model = load_urdf(path);
  check_chain(*model, "base", "ee_right", Eigen::Isometry3d::Identity(), 41);
  check_chain(*model, "base", "ee_left", Eigen::Isometry3d::Identity(), 42);
  EXPECT_EQ(KinematicChain(*model, "base", "ee_left").dof(), 13);
}

TEST(KinematicsTest, ReferenceYamLoadsAndMatchesKdl) {
  const std::string path = testing::shared_robot("yam/yam.urdf");
  if (path.empty()) GTEST_SKIP() << "../shared/robots/yam is absent: reference URDF check skipped";
  const auto model = load_urdf(path);
  check_chain(*model, "base", "gripper", Eigen::Isometry3d::Identity(), 51);
  check_chain(*model, "base", "tip_left", Eigen::Isometry3d::Identity(), 52);  // prismatic joint7
}

TEST(KinematicsTest, OwnDescriptionAgreesWithTheReferenceKinematics) {
  // Our URDFs restate the published figures: the same configuration must give the same
  // flange pose as the reference files (RBY1 right arm flange, YAM flange).
  const std::string rby1 = testing::shared_robot("rby1/rby1a_model_v1.2_effortfix.urdf");
  const std::string yam = testing::shared_robot("yam/yam.urdf");
  if (rby1.empty() || yam.empty()) GTEST_SKIP() << "../shared/robots is absent: comparison skipped";
  const auto ref_body = load_urdf(rby1);
  const auto own_body = load_urdf(scene_dir() + "/egomi_rby1_torso_arms.urdf");
  const KinematicChain ref_r(*ref_body, "base", "link_right_arm_6");
  const KinematicChain own_r(*own_body, "base", "right_arm_flange");
  const auto ref_neck = load_urdf(yam);
  const auto own_neck = load_urdf(scene_dir() + "/egomi_yam_neck.urdf");
  const KinematicChain ref_n(*ref_neck, "base", "gripper");
  const KinematicChain own_n(*own_neck, "neck_base", "neck_flange");
  std::mt19937 rng(61);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::VectorXd q = random_q(own_r, rng);
    EXPECT_LE((ref_r.forward_kinematics(q).matrix() - own_r.forward_kinematics(q).matrix()).cwiseAbs().maxCoeff(), 1e-6)
        << "seed 61 trial " << trial;
    const Eigen::VectorXd qn = random_q(own_n, rng);
    EXPECT_LE((ref_n.forward_kinematics(qn).matrix() - own_n.forward_kinematics(qn).matrix()).cwiseAbs().maxCoeff(), 1e-4)
        << "seed 61 trial " << trial;
  }
}

}  // namespace
}  // namespace egomi::ik
