// The neck's velocity and acceleration limits as the neck driver enforces them, taken from
// the driver's chain configuration by joint name into the scene's neck joint order: the one
// source the head solver plans within (docs/ik_svc.md, "Solvers"), for ik_svc and the
// head-envelope benchmark alike.
#pragma once

#include <Eigen/Core>

#include "ik_svc/robot_scene.hpp"
#include "services/motors/chain_config.hpp"

namespace egomi::ik {

struct NeckRateLimits {
  Eigen::VectorXd velocity_rad_s;       // kNeckDof entries, scene order
  Eigen::VectorXd acceleration_rad_s2;
};

// Throws std::invalid_argument naming a neck joint the chain does not have.
NeckRateLimits neck_rate_limits(const RobotScene& scene, const motors::ChainConfig& chain);

}  // namespace egomi::ik
