// EePoseCache: see ee_pose_cache.hpp.
#include "capture_svc/camera/ee_pose_cache.hpp"

#include <exception>

namespace egomi::camera {

bool EePoseCache::update(const msg::EeState& state) {
  const math::Rot6dLayout layout =
      state.layout() == msg::ROT6D_ROWS ? math::Rot6dLayout::kRows : math::Rot6dLayout::kColumns;
  math::EeVector v;
  for (int i = 0; i < math::kEeDim; ++i) v[i] = state.ee()[static_cast<std::size_t>(i)];
  math::EeSample sample;
  try {
    sample = math::unpack_ee(v, layout);
  } catch (const std::exception&) {
    return false;  // non-finite or degenerate: math::MathError names the field
  }
  const std::lock_guard lock(mutex_);
  sample_ = sample;
  return true;
}

std::optional<Eigen::Isometry3d> EePoseCache::pose(PoseSource source) const {
  const std::lock_guard lock(mutex_);
  if (!sample_) return std::nullopt;
  switch (source) {
    case PoseSource::kHead: return sample_->X_WH;
    case PoseSource::kLeftHand: return sample_->X_WL;
    case PoseSource::kRightHand: return sample_->X_WR;
    case PoseSource::kFixed: return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace egomi::camera
