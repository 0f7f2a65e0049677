// EePoseCache: the latest poses of state/ee (EeState, 29-D layout of
// services/math/ee_vector.hpp) for the simulated cameras: the head camera pose X_WH and the
// TCPs X_WL, X_WR in the world frame W.
//
// update() rejects a state with a non-finite entry or a degenerate rotation (keeping the
// previous one) and returns false so the caller can count it. Before the first accepted
// state pose() returns nullopt (a simulated camera then uses its default pose).
//
// Threading: update() from the reader's listener thread, pose() from the grab threads.
#pragma once

#include <Eigen/Geometry>

#include <mutex>
#include <optional>

#include "capture_svc/camera/camera_config.hpp"
#include "egomi_msgs/EndEffector.h"
#include "services/math/ee_vector.hpp"

namespace egomi::camera {

class EePoseCache {
 public:
  bool update(const msg::EeState& state);
  // The pose carrying a camera: head, left or right TCP; nullopt for kFixed or before the
  // first state.
  std::optional<Eigen::Isometry3d> pose(PoseSource source) const;

 private:
  mutable std::mutex mutex_;
  std::optional<math::EeSample> sample_;
};

}  // namespace egomi::camera
