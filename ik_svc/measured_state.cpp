// MeasuredState: locked store of the latest joint and gripper measurements.
#include "ik_svc/measured_state.hpp"

#include <cmath>

namespace egomi::ik {

Eigen::VectorXd MeasuredSnapshot::body_q() const {
  Eigen::VectorXd q_body(20);
  q_body << q[0], q[1], q[2];
  return q_body;
}

MeasuredState::MeasuredState() {
  for (std::size_t g = 0; g < 4; ++g) state_.q[g] = Eigen::VectorXd::Zero(kGroupSizes[g]);
}

bool MeasuredState::set_joints(Group g, const double* position_rad, int count, int64_t stamp_ns) {
  const auto i = static_cast<std::size_t>(g);
  if (count != kGroupSizes[i] || stamp_ns <= 0) return false;
  for (int k = 0; k < count; ++k) {
    if (!std::isfinite(position_rad[k])) return false;
  }
  const std::lock_guard<std::mutex> lock(mutex_);
  for (int k = 0; k < count; ++k) state_.q[i][k] = position_rad[k];
  state_.stamp_ns[i] = stamp_ns;
  ++state_.updates[i];
  return true;
}

bool MeasuredState::set_grip(bool left, double closure) {
  if (!std::isfinite(closure)) return false;
  const std::lock_guard<std::mutex> lock(mutex_);
  (left ? state_.grip_left : state_.grip_right) = closure;
  return true;
}

MeasuredSnapshot MeasuredState::snapshot() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return state_;
}

}  // namespace egomi::ik
