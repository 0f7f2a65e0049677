// Reading the sparks_svc configuration (sparks_config.hpp).
#include "sparks_svc/sparks_config.hpp"

#include <cmath>

#include "services/config/range.hpp"

namespace egomi::sparks {

SparksParams read_sparks_params(const config::Section& s) {
  using config::Range;
  SparksParams p;
  p.lookback_L = s.get<int>("lookback_L", p.lookback_L, Range::between(1, kMaxLookbackL));
  p.keyframes_K = s.get<int>("keyframes_K", p.keyframes_K, Range::between(1, kMaxKeyframesK));
  p.fov_rad = s.get<double>("fov_deg", p.fov_rad * 180.0 / M_PI, Range{1.0, 179.0}) * M_PI / 180.0;
  p.alpha = s.get<double>("alpha", p.alpha, Range::between(0.0, 2.0));
  p.delta_m = s.get<double>("delta_m", p.delta_m, Range::positive());
  p.w_novelty = s.get<double>("w_novelty", p.w_novelty, Range::non_negative());
  p.w_recency = s.get<double>("w_recency", p.w_recency, Range::non_negative());
  p.w_smoothness = s.get<double>("w_smoothness", p.w_smoothness, Range::non_negative());
  p.smoothness_scale_rad = s.get<double>("smoothness_scale_rad", p.smoothness_scale_rad, Range::positive());
  return p;
}

ServiceConfig read_service_config(const config::Section& section) {
  using config::Range;
  ServiceConfig c;
  c.params = read_sparks_params(section.optional_child("selection"));
  c.layout = math::parse_rot6d_layout(section.one_of("rot6d_layout", {"columns", "rows"}, "columns"));
  c.keyframe_max_width_px = section.get<int>("keyframe_max_width_px", c.keyframe_max_width_px, Range::between(1, 320));
  c.keyframe_max_height_px = section.get<int>("keyframe_max_height_px", c.keyframe_max_height_px, Range::between(1, 240));
  c.max_pose_skew_s = section.get<double>("max_pose_skew_s", c.max_pose_skew_s, Range::positive());
  c.rate_hz = section.get<double>("rate_hz", c.rate_hz, Range::positive());
  return c;
}

}  // namespace egomi::sparks
