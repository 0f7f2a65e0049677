// One tracked body's pose over time (headset or a controller grip, in the VR world V) built
// from its tracked samples only, sampled anywhere in between: positions linear, rotations
// slerp (the UMI convention). Untracked samples are left out, so a short tracking loss is
// bridged and a long one shows as a gap that validation rejects.
//
// Threading: build, then read from any thread.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

namespace egomi::convert {

class PoseTrack {
 public:
  // Samples must come in non-decreasing stamp order; the quaternion is normalised here.
  void add(int64_t stamp_ns, const Eigen::Vector3d& p, const Eigen::Quaterniond& q);

  bool empty() const { return stamp_ns_.empty(); }
  std::size_t size() const { return stamp_ns_.size(); }
  int64_t first_ns() const { return stamp_ns_.front(); }
  int64_t last_ns() const { return stamp_ns_.back(); }

  // Pose at t (first_ns() <= t <= last_ns()); `hint` is the index search starts from, and is
  // advanced, so sampling an increasing grid is O(samples + grid).
  Eigen::Isometry3d sample(int64_t t_ns, std::size_t& hint) const;

  struct Step {
    double value = 0.0;     // the largest gap (s), translation (m) or rotation (rad) step
    int64_t at_ns = 0;      // stamp of the sample that ends it
  };
  // Largest gap between consecutive samples within [from_ns, to_ns] (the range's ends count
  // as samples' neighbours: a body first seen after from_ns has a gap from from_ns).
  Step max_gap(int64_t from_ns, int64_t to_ns) const;
  Step max_translation_step(int64_t from_ns, int64_t to_ns) const;
  Step max_rotation_step(int64_t from_ns, int64_t to_ns) const;

 private:
  std::vector<int64_t> stamp_ns_;
  std::vector<Eigen::Vector3d> p_;
  std::vector<Eigen::Quaterniond> q_;
};

// Linear interpolation of a scalar stream (triggers, gripper closure) at t, clamped to the
// ends; same hint contract as PoseTrack::sample.
double interpolate(const std::vector<int64_t>& stamp_ns, const std::vector<double>& values, int64_t t_ns,
                   std::size_t& hint);

}  // namespace egomi::convert
