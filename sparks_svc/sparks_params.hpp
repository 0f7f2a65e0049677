// The parameters of SPARKS keyframe selection (docs/sparks.md): the lookback window L, the
// memory size K, the diversity thresholds (alpha * FOV, delta) and the weights and scales of
// the three score terms. Plain values; validate() names the first bad one.
//
// Angles are radians; per-step quantities are per selector step (one head frame: 30 Hz for
// the datasets of ./egomi convert and the head camera).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace egomi::sparks {

inline constexpr int kMaxKeyframesK = 8;     // KeyframeSet (idl/Sparks.idl) holds at most 8
inline constexpr int kMaxLookbackL = 10000;  // a bound on the preallocated rings

struct SparksParams {
  int lookback_L = 100;             // past steps a candidate can come from (t-L .. t-1)
  int keyframes_K = 4;              // FIFO memory size
  double fov_rad = 1.5707963267948966;  // head camera horizontal field of view (90 deg)
  double alpha = 0.25;              // angular diversity threshold: alpha * fov_rad
  double delta_m = 0.10;            // translational diversity threshold
  double w_novelty = 1.0;           // weight of phi (viewpoint novelty)
  double w_recency = 0.5;           // weight of psi (recency)
  double w_smoothness = 0.5;        // weight of rho (motion smoothness)
  double smoothness_scale_rad = 0.02;  // omega_0 of rho = exp(-omega / omega_0), rad per step

  double diversity_angle_rad() const { return alpha * fov_rad; }
};

// The dataset column of the keyframe indices (int64[K] per row: frame_index values of the
// episode, oldest first, -1 for an empty slot), written by ./egomi convert and ./egomi sparks index.
inline constexpr const char* kKeyframesKey = "observation.sparks_keyframes";

// Its meta/info.json feature, and the `egomi.sparks` block recording the parameters.
nlohmann::json sparks_feature(const SparksParams& params);
nlohmann::json sparks_info(const SparksParams& params);

// Empty when every field is in range, else "sparks: keyframes_K must be in 1..8 (found 9)".
std::string validate(const SparksParams& params);

}  // namespace egomi::sparks
