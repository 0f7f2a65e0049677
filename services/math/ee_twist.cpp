// Twists of the end-effector sample: see ee_twist.hpp.
#include "services/math/ee_twist.hpp"

namespace egomi::math {
namespace {

Vector6d twist_of(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double dt_s) {
  Vector6d V;
  V.head<3>() = log_so3(b.linear() * a.linear().transpose()) / dt_s;
  V.tail<3>() = (b.translation() - a.translation()) / dt_s;
  return V;
}

Eigen::Isometry3d moved(const Eigen::Isometry3d& X, const Vector6d& V, double tau_s) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = exp_so3(V.head<3>() * tau_s) * X.linear();
  out.translation() = X.translation() + V.tail<3>() * tau_s;
  return out;
}

}  // namespace

EeTwist twist_between(const EeSample& a, const EeSample& b, double dt_s) {
  EeTwist V;
  V.V_W[0] = twist_of(a.X_WL, b.X_WL, dt_s);
  V.V_W[1] = twist_of(a.X_WR, b.X_WR, dt_s);
  V.V_W[2] = twist_of(a.X_WH, b.X_WH, dt_s);
  return V;
}

EeSample extrapolate(const EeSample& s, const EeTwist& V, double tau_s) {
  EeSample out = s;
  out.X_WL = moved(s.X_WL, V.V_W[0], tau_s);
  out.X_WR = moved(s.X_WR, V.V_W[1], tau_s);
  out.X_WH = moved(s.X_WH, V.V_W[2], tau_s);
  return out;
}

std::array<double, kEeTwistDim> pack_twist(const EeTwist& V) {
  std::array<double, kEeTwistDim> out{};
  for (std::size_t e = 0; e < 3; ++e) {
    for (int k = 0; k < 6; ++k) out[6 * e + static_cast<std::size_t>(k)] = V.V_W[e][k];
  }
  return out;
}

EeTwist unpack_twist(const double* values) {
  EeTwist V;
  for (std::size_t e = 0; e < 3; ++e) {
    for (int k = 0; k < 6; ++k) V.V_W[e][k] = values[6 * e + static_cast<std::size_t>(k)];
  }
  return V;
}

bool is_finite(const EeTwist& V) {
  return V.V_W[0].allFinite() && V.V_W[1].allFinite() && V.V_W[2].allFinite();
}

}  // namespace egomi::math
