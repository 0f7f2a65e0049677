// The sparks_svc configuration (deploy/config/sparks_svc.yaml, docs/sparks.md): the
// selection parameters (child `selection`, shared with ./egomi sparks index) and the
// service's own keys. Reading only; bad values are config::ConfigError naming the key.
#pragma once

#include <string>

#include "services/config/section.hpp"
#include "services/math/rot6d.hpp"
#include "sparks_svc/sparks_params.hpp"

namespace egomi::sparks {

struct ServiceConfig {
  SparksParams params;
  math::Rot6dLayout layout = math::kDefaultRot6dLayout;  // of state/ee; others are counted
  int keyframe_max_width_px = 320;   // downscaled keyframes fit this box (aspect kept)
  int keyframe_max_height_px = 240;  // width * height * 3 <= kKeyframeMaxBytes
  double max_pose_skew_s = 0.02;     // a frame takes the state/ee sample nearest its stamp
  double rate_hz = 30.0;             // expected head camera rate (health loop target)
};

// The `selection` map: lookback_L, keyframes_K, fov_deg, alpha, delta_m, w_novelty,
// w_recency, w_smoothness, smoothness_scale_rad (all optional, defaults of SparksParams).
SparksParams read_sparks_params(const config::Section& selection);

// The whole service section.
ServiceConfig read_service_config(const config::Section& section);

}  // namespace egomi::sparks
