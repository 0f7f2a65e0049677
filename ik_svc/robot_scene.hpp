// RobotScene: the EgoMI robot assembled from its description (ik_svc/robot/): the RBY1
// torso-and-arms URDF, the YAM neck URDF, and the YAML scene that mounts the neck base on a
// torso link (X_TN), puts the head camera on the neck flange (X_FC) and each TCP on its arm
// flange (X_FT). URDFs are parsed with urdfdom.
//
// Frames: W is the body URDF's root (robot base), L/R the left/right TCPs, N the neck base,
// C the head camera. Joint vectors: body q (20) = [torso 0-5, left arm 6-12, right arm
// 13-19]; neck q (6). Units m, rad.
//
// Threading: immutable after load; every const method is safe from any thread.
// load() throws config::ConfigError for a bad scene file and std::invalid_argument for a
// URDF that does not parse or lacks a named link.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <urdf_model/model.h>

#include "ik_svc/kinematic_chain.hpp"

namespace egomi::ik {

inline constexpr int kTorsoDof = 6;
inline constexpr int kArmDof = 7;
inline constexpr int kBodyDof = kTorsoDof + 2 * kArmDof;  // 20
inline constexpr int kNeckDof = 6;
inline constexpr int kLeftArmOffset = kTorsoDof;            // 6
inline constexpr int kRightArmOffset = kTorsoDof + kArmDof;  // 13

/// Parses a URDF file with urdfdom. Throws std::invalid_argument naming the file.
std::shared_ptr<urdf::ModelInterface> load_urdf(const std::filesystem::path& path);

/// A pose in the scene file: {xyz: [x, y, z], rpy: [r, p, y]} (URDF convention).
Eigen::Isometry3d pose_from_xyz_rpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy);

class RobotScene {
 public:
  /// Loads the scene YAML; URDF paths in it are relative to the scene file.
  static RobotScene load(const std::filesystem::path& scene_yaml);
  /// The scene shipped with the project (ik_svc/robot/egomi_scene.yaml in the source tree,
  /// share/egomi/robot/ in the build and install trees), found relative to the executable.
  static std::filesystem::path default_scene_path();

  /// Left and right TCP chains (W -> torso -> arm -> TCP), 13 DoF each.
  const KinematicChain& left_chain() const { return *left_; }
  const KinematicChain& right_chain() const { return *right_; }
  /// W -> the neck mount link (the torso joints only).
  const KinematicChain& mount_chain() const { return *mount_; }
  /// N -> camera C (neck flange then X_FC), 6 DoF.
  const KinematicChain& neck_chain() const { return *neck_; }
  const Eigen::Isometry3d& X_TN() const { return X_TN_; }
  const urdf::ModelInterface& body_model() const { return *body_model_; }
  const urdf::ModelInterface& neck_model() const { return *neck_model_; }

  /// Names per group: "torso", "arm_left", "arm_right", "neck".
  const std::vector<std::string>& joint_names(const std::string& group) const;
  /// Body (20) and neck (6) limits and velocity limits.
  const Eigen::VectorXd& body_lower() const { return body_lower_; }
  const Eigen::VectorXd& body_upper() const { return body_upper_; }
  const Eigen::VectorXd& body_velocity() const { return body_velocity_; }
  const Eigen::VectorXd& neck_lower() const { return neck_lower_; }
  const Eigen::VectorXd& neck_upper() const { return neck_upper_; }
  const Eigen::VectorXd& neck_velocity() const { return neck_velocity_; }
  /// Nominal postures (scene `body.q_nominal_rad`, `neck.q_nominal_rad`): the rest posture
  /// of the solvers and the pose the robot starts and homes at. Inside the limits (checked).
  const Eigen::VectorXd& body_nominal() const { return body_nominal_; }
  const Eigen::VectorXd& neck_nominal() const { return neck_nominal_; }

  /// The 13 chain joints of one side, gathered from body q (20).
  static Eigen::VectorXd side_q(const Eigen::VectorXd& q_body, bool left);
  Eigen::Isometry3d X_WL(const Eigen::VectorXd& q_body) const;
  Eigen::Isometry3d X_WR(const Eigen::VectorXd& q_body) const;
  /// Neck base in W from the torso joints (6).
  Eigen::Isometry3d X_WN(const Eigen::VectorXd& q_torso) const;
  /// Head camera in W.
  Eigen::Isometry3d X_WC(const Eigen::VectorXd& q_torso, const Eigen::VectorXd& q_neck) const;

 private:
  RobotScene() = default;

  std::shared_ptr<urdf::ModelInterface> body_model_;
  std::shared_ptr<urdf::ModelInterface> neck_model_;
  std::shared_ptr<KinematicChain> left_, right_, mount_, neck_;
  Eigen::Isometry3d X_TN_ = Eigen::Isometry3d::Identity();
  std::vector<std::string> torso_names_, left_names_, right_names_, neck_names_;
  Eigen::VectorXd body_lower_, body_upper_, body_velocity_;
  Eigen::VectorXd neck_lower_, neck_upper_, neck_velocity_;
  Eigen::VectorXd body_nominal_, neck_nominal_;
};

}  // namespace egomi::ik
