// neck_rate_limits(): see neck_rate_limits.hpp.
#include "ik_svc/neck_rate_limits.hpp"

#include <algorithm>
#include <stdexcept>

namespace egomi::ik {

NeckRateLimits neck_rate_limits(const RobotScene& scene, const motors::ChainConfig& chain) {
  const std::vector<std::string>& names = scene.joint_names("neck");
  NeckRateLimits limits{Eigen::VectorXd(kNeckDof), Eigen::VectorXd(kNeckDof)};
  for (int i = 0; i < kNeckDof; ++i) {
    const std::string& name = names[static_cast<std::size_t>(i)];
    const auto it = std::find_if(chain.motors.begin(), chain.motors.end(),
                                 [&](const motors::MotorConfig& m) { return m.joint == name; });
    if (it == chain.motors.end()) {
      throw std::invalid_argument("chain '" + chain.group + "' has no joint " + name);
    }
    limits.velocity_rad_s[i] = it->max_velocity_rad_s;
    limits.acceleration_rad_s2[i] = it->max_acceleration_rad_s2;
  }
  return limits;
}

}  // namespace egomi::ik
