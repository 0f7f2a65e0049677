// KinematicChain: the serial path of a URDF from a root link to a tip link, with forward
// kinematics and the analytic geometric Jacobian. Revolute, continuous, prismatic and fixed
// joints; fixed joints are folded into the next actuated joint's origin at build time.
//
// Frames: R is the chain's root link, E the tip link followed by an optional fixed offset
// X_tip (e.g. a TCP or the head camera). The Jacobian J_R (6 x n, ROTATION FIRST, as
// log_se3 and Drake) maps qdot to the spatial velocity [w_RE; v_RE] of E's origin, both
// expressed in R. Units: m, rad; prismatic joints in m.
//
// Threading: immutable after construction; forward_kinematics and jacobian are const and
// allocation-free when the output already has the right size, safe from any thread.
// Construction throws std::invalid_argument when the links are missing or not connected.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <urdf_model/model.h>

namespace egomi::ik {

enum class JointType { kRevolute, kContinuous, kPrismatic };

/// One actuated joint of a chain. X_PJ: the joint frame in the previous actuated joint's
/// child frame (or in R for the first), with every fixed joint in between folded in.
struct ChainJoint {
  std::string name;
  std::string child_link;  // the URDF link this joint moves
  JointType type = JointType::kRevolute;
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitZ();  // unit axis in the joint frame
  double lower = 0.0;        // rad or m; -inf for continuous joints
  double upper = 0.0;        // rad or m; +inf for continuous joints
  double velocity = 0.0;     // rad/s or m/s, 0 when the URDF gives none
};

class KinematicChain {
 public:
  /// The path root_link -> tip_link of model, then X_tip. Throws std::invalid_argument.
  KinematicChain(const urdf::ModelInterface& model, const std::string& root_link,
                 const std::string& tip_link,
                 const Eigen::Isometry3d& X_tip = Eigen::Isometry3d::Identity());

  int dof() const { return static_cast<int>(joints_.size()); }
  const std::vector<ChainJoint>& joints() const { return joints_; }
  /// Fixed transform from the last actuated joint's child frame (R when dof() == 0) to E.
  const Eigen::Isometry3d& X_LE() const { return X_LE_; }
  const std::string& root_link() const { return root_link_; }
  const std::string& tip_link() const { return tip_link_; }

  /// X_RE(q). q has dof() entries.
  Eigen::Isometry3d forward_kinematics(const Eigen::Ref<const Eigen::VectorXd>& q) const;

  /// X_RE(q) and J_R(q) (6 x dof(), rotation rows first) in one pass.
  void forward_kinematics_and_jacobian(const Eigen::Ref<const Eigen::VectorXd>& q,
                                       Eigen::Isometry3d& X_RE,
                                       Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> J_R) const;

 private:
  Eigen::Isometry3d joint_motion(const ChainJoint& joint, double q) const;

  std::string root_link_;
  std::string tip_link_;
  std::vector<ChainJoint> joints_;
  Eigen::Isometry3d X_LE_ = Eigen::Isometry3d::Identity();
};

/// The pose of a URDF origin (xyz, rpy).
Eigen::Isometry3d pose_from_urdf(const urdf::Pose& pose);

}  // namespace egomi::ik
