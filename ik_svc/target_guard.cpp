// TargetGuard: finite, layout, rot6d and workspace checks of a 29-D target.
#include "ik_svc/target_guard.hpp"

namespace egomi::ik {

TargetCheck TargetGuard::check(const math::EeVector& ee, math::Rot6dLayout layout) const {
  TargetCheck out;
  if (!ee.allFinite()) {
    out.reason = "non_finite_target";
    return out;
  }
  if (layout != layout_) {
    out.reason = "layout_mismatch";
    return out;
  }
  const auto pose = [&](int rot, int pos, Eigen::Isometry3d& X) {
    const std::optional<Eigen::Matrix3d> R = math::try_decode_rot6d(ee.segment<6>(rot), layout_);
    if (!R) return false;
    X = Eigen::Isometry3d::Identity();
    X.linear() = *R;
    X.translation() = ee.segment<3>(pos);
    return true;
  };
  math::EeSample s;
  if (!pose(math::kLeftRot6d, math::kLeftPos, s.X_WL) || !pose(math::kRightRot6d, math::kRightPos, s.X_WR) ||
      !pose(math::kHeadRot6d, math::kHeadPos, s.X_WH)) {
    out.reason = "degenerate_rotation";
    return out;
  }
  for (const Eigen::Isometry3d* X : {&s.X_WL, &s.X_WR, &s.X_WH}) {
    if (X->translation().norm() > max_reach_m_ || X->translation().z() < min_z_m_) {
      out.reason = "absurd_target";
      return out;
    }
  }
  s.grip_left = ee[math::kLeftGrip];
  s.grip_right = ee[math::kRightGrip];
  out.sample = s;
  return out;
}

}  // namespace egomi::ik
