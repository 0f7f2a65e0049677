// Range checks of SparksParams (sparks_params.hpp).
#include "sparks_svc/sparks_params.hpp"

#include <cmath>
#include <sstream>

namespace egomi::sparks {

std::string validate(const SparksParams& p) {
  std::ostringstream out;
  const auto bad = [&out](const char* name, const char* expected, double found) {
    out << "sparks: " << name << " must be " << expected << " (found " << found << ")";
    return out.str();
  };
  if (p.lookback_L < 1 || p.lookback_L > kMaxLookbackL) return bad("lookback_L", "in 1..10000", p.lookback_L);
  if (p.keyframes_K < 1 || p.keyframes_K > kMaxKeyframesK) return bad("keyframes_K", "in 1..8", p.keyframes_K);
  if (!(p.fov_rad > 0.0 && p.fov_rad < M_PI)) return bad("fov_rad", "in (0, pi)", p.fov_rad);
  if (!(p.alpha >= 0.0 && p.alpha <= 2.0)) return bad("alpha", "in [0, 2]", p.alpha);
  if (!(p.delta_m > 0.0 && std::isfinite(p.delta_m))) return bad("delta_m", "> 0 and finite", p.delta_m);
  const double weights[] = {p.w_novelty, p.w_recency, p.w_smoothness};
  const char* names[] = {"w_novelty", "w_recency", "w_smoothness"};
  for (int i = 0; i < 3; ++i) {
    if (!(weights[i] >= 0.0 && std::isfinite(weights[i]))) return bad(names[i], ">= 0 and finite", weights[i]);
  }
  if (!(p.smoothness_scale_rad > 0.0 && std::isfinite(p.smoothness_scale_rad))) {
    return bad("smoothness_scale_rad", "> 0 and finite", p.smoothness_scale_rad);
  }
  return {};
}

nlohmann::json sparks_feature(const SparksParams& params) {
  return {{"dtype", "int64"}, {"shape", {params.keyframes_K}}, {"names", nullptr}};
}

nlohmann::json sparks_info(const SparksParams& p) {
  return {{"column", kKeyframesKey},
          {"layout", "frame_index values of the episode, oldest first, -1 for an empty slot"},
          {"lookback_L", p.lookback_L},
          {"keyframes_K", p.keyframes_K},
          {"fov_deg", p.fov_rad * 180.0 / M_PI},
          {"alpha", p.alpha},
          {"delta_m", p.delta_m},
          {"w_novelty", p.w_novelty},
          {"w_recency", p.w_recency},
          {"w_smoothness", p.w_smoothness},
          {"smoothness_scale_rad", p.smoothness_scale_rad},
          {"forward_axis", "x column of R_WH (observation.state 20..25)"}};
}

}  // namespace egomi::sparks
