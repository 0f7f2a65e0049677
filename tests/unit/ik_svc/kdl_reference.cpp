// KDL reference chains from urdfdom models, and the location of the shared reference URDFs.
#include "tests/unit/ik_svc/kdl_reference.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <vector>

namespace egomi::ik::testing {
namespace {

KDL::Frame frame_of(const urdf::Pose& p) {
  double x = 0, y = 0, z = 0, w = 1;
  p.rotation.getQuaternion(x, y, z, w);
  return KDL::Frame(KDL::Rotation::Quaternion(x, y, z, w),
                    KDL::Vector(p.position.x, p.position.y, p.position.z));
}

}  // namespace

KDL::Frame to_kdl(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d& R = X.linear();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0),
                                  R(2, 1), R(2, 2)),
                    KDL::Vector(X.translation().x(), X.translation().y(), X.translation().z()));
}

Eigen::Isometry3d to_eigen(const KDL::Frame& F) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = F.M(static_cast<unsigned>(r), static_cast<unsigned>(c));
    X.translation()[r] = F.p(static_cast<unsigned>(r));
  }
  return X;
}

KDL::Chain kdl_chain(const urdf::ModelInterface& model, const std::string& root_link,
                     const std::string& tip_link, const Eigen::Isometry3d& X_tip) {
  std::vector<urdf::JointConstSharedPtr> path;
  urdf::LinkConstSharedPtr link = model.getLink(tip_link);
  while (link && link->name != root_link) {
    if (!link->parent_joint) throw std::invalid_argument("kdl_chain: not connected");
    path.push_back(link->parent_joint);
    link = model.getLink(link->parent_joint->parent_link_name);
  }
  if (!link) throw std::invalid_argument("kdl_chain: no link " + tip_link);
  std::reverse(path.begin(), path.end());
  KDL::Chain chain;
  for (const urdf::JointConstSharedPtr& j : path) {
    const KDL::Frame F = frame_of(j->parent_to_joint_origin_transform);
    const KDL::Vector axis = F.M * KDL::Vector(j->axis.x, j->axis.y, j->axis.z);
    KDL::Joint joint(j->name, KDL::Joint::None);
    if (j->type == urdf::Joint::REVOLUTE || j->type == urdf::Joint::CONTINUOUS) {
      joint = KDL::Joint(j->name, F.p, axis, KDL::Joint::RotAxis);
    } else if (j->type == urdf::Joint::PRISMATIC) {
      joint = KDL::Joint(j->name, F.p, axis, KDL::Joint::TransAxis);
    }
    chain.addSegment(KDL::Segment(j->child_link_name, joint, F));
  }
  chain.addSegment(KDL::Segment("tip", KDL::Joint(KDL::Joint::None), to_kdl(X_tip)));
  return chain;
}

std::string shared_robot(const std::string& relative) {
  // Tests run from <build>/tests; the source tree is found from this file's location.
  const std::filesystem::path here(__FILE__);
  const std::filesystem::path root = here.parent_path().parent_path().parent_path().parent_path();
  const std::filesystem::path p = root.parent_path() / "shared" / "robots" / relative;
  return std::filesystem::exists(p) ? p.string() : std::string();
}

}  // namespace egomi::ik::testing
