// HeadView: what SPARKS needs of one head camera pose, its viewing direction and position in
// the world frame W. The head camera looks along the x axis of its body frame (robot
// convention: x forward, y left, z up; capture_svc/synth/synth_main.cpp optical() maps that
// x to the renderer's optical z), so forward_W is the first column of R_WH.
//
// A view with a non-finite entry or a rotation that does not decode stands for a frame
// whose pose is missing; the selector skips it (and counts it). Pure functions.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <span>
#include <vector>

#include "services/math/rot6d.hpp"

namespace egomi::sparks {

struct HeadView {
  Eigen::Vector3d forward_W = Eigen::Vector3d::UnitX();  // unit viewing direction in W
  Eigen::Vector3d p_WH = Eigen::Vector3d::Zero();        // head camera position in W (m)
  Eigen::Quaterniond q_WH = Eigen::Quaterniond::Identity();  // full orientation R_WH (published)

  bool finite() const { return forward_W.allFinite() && p_WH.allFinite(); }
  // A view that the selector skips (all NaN).
  static HeadView missing();
};

// From a head camera pose X_WH (body axes): forward = R_WH.col(0).
HeadView head_view(const Eigen::Isometry3d& X_WH);

// From the head part of a 29-D end-effector vector (services/math/ee_vector.hpp: r6 at
// 20..25, p at 26..28) in `layout`. missing() when an entry is non-finite or the rot6d is
// degenerate. `ee` must hold at least 29 values.
HeadView head_view_from_ee(std::span<const double> ee, math::Rot6dLayout layout);
HeadView head_view_from_ee(std::span<const float> ee, math::Rot6dLayout layout);

// The views of rows of a row-major float matrix with `row_dim` values per row (the
// observation.state column of a dataset: 29 per row).
std::vector<HeadView> head_views_from_rows(std::span<const float> rows, int row_dim,
                                           math::Rot6dLayout layout);

}  // namespace egomi::sparks
