// TargetGuard: the safety check of every incoming target/ee before any solver sees it.
// A target is rejected, with a reason that becomes a health error counter, when: an entry
// is NaN or infinite ("non_finite_target"), its rot6d layout differs from the configured
// one ("layout_mismatch"), a rot6d block is degenerate ("degenerate_rotation"), or a
// position lies farther than max_reach_m from the robot base origin or below min_z_m
// ("absurd_target"). Accepted targets come back as world-frame poses.
//
// Threading: stateless after construction; check() is const and safe from any thread.
#pragma once

#include <optional>
#include <string_view>

#include "services/math/ee_vector.hpp"

namespace egomi::ik {

struct TargetCheck {
  std::optional<math::EeSample> sample;  // set when accepted
  std::string_view reason;               // set when rejected
};

class TargetGuard {
 public:
  TargetGuard(math::Rot6dLayout layout, double max_reach_m, double min_z_m)
      : layout_(layout), max_reach_m_(max_reach_m), min_z_m_(min_z_m) {}

  /// ee: the 29-D vector; layout: the layout the message says it uses.
  TargetCheck check(const math::EeVector& ee, math::Rot6dLayout layout) const;

 private:
  math::Rot6dLayout layout_;
  double max_reach_m_;
  double min_z_m_;
};

}  // namespace egomi::ik
