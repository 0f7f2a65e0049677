// The three terms of the SPARKS score J(tau) = w_n phi + w_r psi + w_s rho (docs/sparks.md):
//
//   phi(theta) = min(theta / FOV, 1)           viewpoint novelty: theta = angle between the
//                                              forward axes at tau and at the current step t;
//                                              a frame a whole FOV away shares nothing with
//                                              the current view, so novelty saturates there
//   psi(age)   = 1 - (age - 1) / L             recency: age = t - tau in 1..L, 1 for the
//                                              previous step, 1/L for the oldest in the window
//   rho(omega) = exp(-omega / omega_0)         motion smoothness: omega = angle between the
//                                              forward axes at tau and at the frame before it
//                                              (rad per step); 1 for a still head (sharp,
//                                              fixated), 1/e at omega_0
//
// Each term is in [0, 1]. Pure, inline: the selector calls them L times per step.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>

namespace egomi::sparks {

// Angle between two unit vectors (rad, 0..pi); acos of the clamped dot product.
inline double unit_angle_rad(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.dot(b), -1.0, 1.0));
}

inline double novelty_phi(double theta_rad, double fov_rad) {
  return std::min(theta_rad / fov_rad, 1.0);
}

inline double recency_psi(int64_t age_steps, int lookback_L) {
  return 1.0 - static_cast<double>(age_steps - 1) / static_cast<double>(lookback_L);
}

inline double smoothness_rho(double omega_rad, double scale_rad) {
  return std::exp(-omega_rad / scale_rad);
}

}  // namespace egomi::sparks
