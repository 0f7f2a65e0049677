// The rate of change of the 29-D end-effector sample's three poses, and the sample it
// predicts a short time ahead. The gateway publishes the ensembled target's twist with
// target/ee, so that ik_svc can solve for where the target will be when the joints get there
// (latency compensation, docs/ik_svc.md "Latency compensation").
//
// Per effector (left TCP, right TCP, head camera, in that order) the twist V_W = [w_W; v_W]:
// w_W the angular velocity (rad/s) and v_W the velocity of the frame's origin (m/s), both
// expressed in the world frame W. A pose X = (R, p) moves as R(t + tau) = exp(w tau) R(t),
// p(t + tau) = p(t) + v tau. Grips have no rate here (the gateway commands them directly).
#pragma once

#include <array>

#include "services/math/ee_vector.hpp"
#include "services/math/se3.hpp"

namespace egomi::math {

inline constexpr int kEeTwistDim = 18;  // [w_L v_L w_R v_R w_H v_H]

struct EeTwist {
  std::array<Vector6d, 3> V_W{Vector6d::Zero(), Vector6d::Zero(), Vector6d::Zero()};  // L, R, H
};

/// The constant twist that carries every pose of `a` to the pose of `b` in dt_s (> 0).
EeTwist twist_between(const EeSample& a, const EeSample& b, double dt_s);

/// `s` moved by `V` for tau_s (grips unchanged).
EeSample extrapolate(const EeSample& s, const EeTwist& V, double tau_s);

std::array<double, kEeTwistDim> pack_twist(const EeTwist& V);
EeTwist unpack_twist(const double* values);  // kEeTwistDim values
bool is_finite(const EeTwist& V);

}  // namespace egomi::math
