// KinematicChain: path extraction from urdfdom, forward kinematics, geometric Jacobian.
#include "ik_svc/kinematic_chain.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace egomi::ik {

Eigen::Isometry3d pose_from_urdf(const urdf::Pose& pose) {
  double qx = 0.0, qy = 0.0, qz = 0.0, qw = 1.0;
  pose.rotation.getQuaternion(qx, qy, qz, qw);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

KinematicChain::KinematicChain(const urdf::ModelInterface& model, const std::string& root_link,
                               const std::string& tip_link, const Eigen::Isometry3d& X_tip)
    : root_link_(root_link), tip_link_(tip_link) {
  if (!model.getLink(root_link)) {
    throw std::invalid_argument("kinematic chain: no link '" + root_link + "' in " + model.getName());
  }
  urdf::LinkConstSharedPtr link = model.getLink(tip_link);
  if (!link) {
    throw std::invalid_argument("kinematic chain: no link '" + tip_link + "' in " + model.getName());
  }
  std::vector<urdf::JointConstSharedPtr> path;  // tip -> root
  while (link->name != root_link) {
    if (!link->parent_joint) {
      throw std::invalid_argument("kinematic chain: '" + tip_link + "' is not below '" +
                                  root_link + "' in " + model.getName());
    }
    path.push_back(link->parent_joint);
    link = model.getLink(link->parent_joint->parent_link_name);
  }
  std::reverse(path.begin(), path.end());
  Eigen::Isometry3d X_pending = Eigen::Isometry3d::Identity();
  for (const urdf::JointConstSharedPtr& j : path) {
    const Eigen::Isometry3d X_origin = pose_from_urdf(j->parent_to_joint_origin_transform);
    if (j->type == urdf::Joint::FIXED) {
      X_pending = X_pending * X_origin;
      continue;
    }
    ChainJoint cj;
    cj.name = j->name;
    cj.child_link = j->child_link_name;
    switch (j->type) {
      case urdf::Joint::REVOLUTE: cj.type = JointType::kRevolute; break;
      case urdf::Joint::CONTINUOUS: cj.type = JointType::kContinuous; break;
      case urdf::Joint::PRISMATIC: cj.type = JointType::kPrismatic; break;
      default:
        throw std::invalid_argument("kinematic chain: joint '" + j->name +
                                    "' has a type the chain does not support (floating/planar)");
    }
    cj.X_PJ = X_pending * X_origin;
    X_pending = Eigen::Isometry3d::Identity();
    const Eigen::Vector3d axis(j->axis.x, j->axis.y, j->axis.z);
    if (axis.norm() < 1e-12) {
      throw std::invalid_argument("kinematic chain: joint '" + j->name + "' has a zero axis");
    }
    cj.axis_J = axis.normalized();
    constexpr double kInf = std::numeric_limits<double>::infinity();
    if (cj.type == JointType::kContinuous || !j->limits) {
      cj.lower = -kInf;
      cj.upper = kInf;
    } else {
      cj.lower = j->limits->lower;
      cj.upper = j->limits->upper;
    }
    cj.velocity = j->limits ? j->limits->velocity : 0.0;
    joints_.push_back(cj);
  }
  X_LE_ = X_pending * X_tip;
}

Eigen::Isometry3d KinematicChain::joint_motion(const ChainJoint& joint, double q) const {
  Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
  if (joint.type == JointType::kPrismatic) {
    M.translation() = joint.axis_J * q;
  } else {
    M.linear() = Eigen::AngleAxisd(q, joint.axis_J).toRotationMatrix();
  }
  return M;
}

Eigen::Isometry3d KinematicChain::forward_kinematics(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    X = X * joints_[i].X_PJ * joint_motion(joints_[i], q[static_cast<Eigen::Index>(i)]);
  }
  return X * X_LE_;
}

void KinematicChain::forward_kinematics_and_jacobian(
    const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Isometry3d& X_RE,
    Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> J_R) const {
  // First pass: each joint's axis and origin in R; second: columns from the tip position.
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    const ChainJoint& joint = joints_[i];
    X = X * joint.X_PJ;
    const auto col = static_cast<Eigen::Index>(i);
    J_R.col(col).head<3>() = X.linear() * joint.axis_J;  // axis in R (temporarily)
    J_R.col(col).tail<3>() = X.translation();            // joint origin in R (temporarily)
    X = X * joint_motion(joint, q[col]);
  }
  X_RE = X * X_LE_;
  const Eigen::Vector3d p_RE = X_RE.translation();
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    const auto col = static_cast<Eigen::Index>(i);
    const Eigen::Vector3d a = J_R.col(col).head<3>();
    const Eigen::Vector3d p = J_R.col(col).tail<3>();
    if (joints_[i].type == JointType::kPrismatic) {
      J_R.col(col).head<3>().setZero();
      J_R.col(col).tail<3>() = a;
    } else {
      J_R.col(col).tail<3>() = a.cross(p_RE - p);
    }
  }
}

}  // namespace egomi::ik
