// An independent KDL::Chain built straight from a urdfdom model (the kdl_parser recipe:
// one segment per joint, joint axis rotated into the parent frame, origin as f_tip), used
// by the kinematics tests and the ik benchmark as the reference implementation.
// Throws std::invalid_argument when the links are not connected.
#pragma once

#include <string>

#include <Eigen/Geometry>
#include <kdl/chain.hpp>
#include <kdl/frames.hpp>
#include <urdf_model/model.h>

namespace egomi::ik::testing {

KDL::Chain kdl_chain(const urdf::ModelInterface& model, const std::string& root_link,
                     const std::string& tip_link,
                     const Eigen::Isometry3d& X_tip = Eigen::Isometry3d::Identity());

Eigen::Isometry3d to_eigen(const KDL::Frame& F);
KDL::Frame to_kdl(const Eigen::Isometry3d& X);

/// Path of a file under ../shared/robots beside the repository, or "" when absent.
std::string shared_robot(const std::string& relative);

}  // namespace egomi::ik::testing
