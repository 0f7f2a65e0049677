// The scripted operator: key poses per task, joined by minimum-jerk interpolation, the head
// about its neck pivot (operator_script.hpp).
#include "capture_svc/synth/operator_script.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "services/math/head_pivot.hpp"

namespace egomi::capture {

namespace {

// Orientation of a camera or a grip looking along `forward` with z of the result up-ish:
// x forward, y left, z up (the robot convention for tools and the head camera).
Eigen::Isometry3d looking(const Eigen::Vector3d& p_W, double yaw_rad, double pitch_rad) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  X.translation() = p_W;
  return X;
}

// Minimum-jerk blend 0..1.
double min_jerk(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
}

Eigen::Isometry3d blend(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double s) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = a.translation() + s * (b.translation() - a.translation());
  X.linear() = Eigen::Quaterniond(a.linear()).slerp(s, Eigen::Quaterniond(b.linear())).toRotationMatrix();
  return X;
}

const char* const kColours[] = {"red", "green", "blue", "yellow"};

constexpr double kHandHeight_m = 1.0;
constexpr double kHover_m = 0.15;       // above an object before the grasp
constexpr double kGraspHeight_m = 0.06;  // grip centre above the can's base
constexpr double kSideCanCentre_m = 0.06;  // what the memory task looks at on the side can
// Turning back to the table after the look aside: slower than the look itself.
constexpr double kReturnHeadPeak_rad_per_s = 1.2;

// A minimum-jerk move through angle A over T seconds peaks at kMinJerkPeakFactor * A / T.
constexpr double kMinJerkPeakFactor = 1.875;

}  // namespace

const char* task_name(SynthTask task) {
  return task == SynthTask::kTabletopTransfer ? "tabletop_transfer" : "memory";
}

OperatorScript::OperatorScript(SynthTask task, uint32_t seed) : task_(task), seed_(seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.03, 0.03);
  for (int i = 0; i < 3; ++i) {
    scene_.cans_W.push_back(Eigen::Vector3d(0.5 + jitter(rng), -0.15 + 0.15 * i + jitter(rng), scene_.table_height_m));
    scene_.can_colours.emplace_back(kColours[i]);
  }
  scene_.side_can_colour = kColours[std::uniform_int_distribution<int>(0, 2)(rng)];
  scene_.side_can_W += Eigen::Vector3d(jitter(rng), jitter(rng), 0.0);
  build(rng);
}

OperatorScript::OperatorScript(SynthTask task, uint32_t seed, SceneLayout scene)
    : task_(task), seed_(seed), scene_(std::move(scene)) {
  std::mt19937 rng(seed);
  build(rng);
}

void OperatorScript::build(std::mt19937& rng) {
  time_scale_ = std::uniform_real_distribution<double>(0.9, 1.1)(rng);
  OperatorSample rest;
  rest.X_WH = head(0.0, 0.5);
  rest.X_WL = looking({0.25, 0.25, kHandHeight_m}, 0.0, 0.6);
  rest.X_WR = looking({0.25, -0.25, kHandHeight_m}, 0.0, 0.6);
  keys_.push_back({0.0, rest});
  if (task_ == SynthTask::kTabletopTransfer) {
    build_transfer();
  } else {
    build_memory();
  }
}

void OperatorScript::add(double dt_s, const OperatorSample& pose, double head_peak_rad_per_s) {
  const Eigen::Matrix3d& R_from = keys_.back().pose.X_WH.linear();
  const double head_angle_rad = Eigen::AngleAxisd(R_from.transpose() * pose.X_WH.linear()).angle();
  const double move_s = std::max(dt_s * time_scale_, kMinJerkPeakFactor * head_angle_rad / head_peak_rad_per_s);
  keys_.push_back({keys_.back().t_s + move_s, pose});
}

Eigen::Isometry3d OperatorScript::head(double yaw_rad, double pitch_rad) const {
  return math::head_pose_about_pivot(scene_.neck_pivot_W, yaw_rad, pitch_rad);
}

Eigen::Isometry3d OperatorScript::head_looking_at(const Eigen::Vector3d& p_WT) const {
  return math::head_pose_about_pivot(scene_.neck_pivot_W, math::head_angles_looking_at(scene_.neck_pivot_W, p_WT));
}

// Looks down at the can and brings the right hand above it (approach_s), down to it, and
// closes.
void OperatorScript::grasp_with_right(OperatorSample& s, const Eigen::Vector3d& can, double approach_s) {
  s.X_WH = head_looking_at(can + Eigen::Vector3d(0, 0, kGraspHeight_m));
  s.X_WR = looking(can + Eigen::Vector3d(0, 0, kHover_m + kGraspHeight_m), 0.0, 0.3);
  add(approach_s, s);
  s.X_WR = looking(can + Eigen::Vector3d(0, 0, kGraspHeight_m), 0.0, 0.3);
  add(0.6, s);
  s.trigger_right = 1.0;
  add(0.4, s);
}

void OperatorScript::build_transfer() {
  prompt_ = "pick up the can and put it in the left bin";
  const Eigen::Vector3d can = scene_.cans_W[0];
  OperatorSample s = last();
  for (double yaw : {0.35, -0.35, 0.0}) {  // scan the table
    s.X_WH = head(yaw, 0.6);
    add(0.8, s);
  }
  grasp_with_right(s, can, 1.2);
  const Eigen::Vector3d handover{0.45, 0.0, kHandHeight_m + 0.05};
  s.X_WR = looking(handover + Eigen::Vector3d(0, -0.04, 0), 0.3, 0.0);
  s.X_WH = head_looking_at(handover);
  add(1.2, s);
  s.X_WL = looking(handover + Eigen::Vector3d(0, 0.04, 0), -0.3, 0.0);
  add(1.0, s);
  s.trigger_left = 1.0;
  add(0.4, s);
  s.trigger_right = 0.0;
  add(0.4, s);
  s.X_WR = looking({0.25, -0.25, kHandHeight_m}, 0.0, 0.6);
  s.X_WL = looking(scene_.bin_left_W + Eigen::Vector3d(0, 0, 0.25), 0.0, 0.5);
  s.X_WH = head_looking_at(scene_.bin_left_W);
  add(1.4, s);
  s.trigger_left = 0.0;
  add(0.5, s);
  s.X_WL = looking({0.25, 0.25, kHandHeight_m}, 0.0, 0.6);
  s.X_WH = head(0.0, 0.5);
  add(1.0, s);
}

void OperatorScript::build_memory() {
  prompt_ = "look at the can on the side table, then put the can of the same colour in the right bin";
  const auto it = std::find(scene_.can_colours.begin(), scene_.can_colours.end(), scene_.side_can_colour);
  const Eigen::Vector3d can = scene_.cans_W[static_cast<std::size_t>(it - scene_.can_colours.begin())];
  OperatorSample s = last();
  s.X_WH = head_looking_at(scene_.side_can_W + Eigen::Vector3d(0, 0, kSideCanCentre_m));
  add(0.0, s);  // a quick look left, as fast as the head turns
  add(1.0, s);  // hold: remember the colour
  s.X_WH = head(0.0, 0.65);
  add(1.2, s, kReturnHeadPeak_rad_per_s);  // back to the table
  grasp_with_right(s, can, 1.3);
  s.X_WR = looking(scene_.bin_right_W + Eigen::Vector3d(0, 0, 0.25), 0.0, 0.5);
  s.X_WH = head_looking_at(scene_.bin_right_W);
  add(1.4, s);
  s.trigger_right = 0.0;
  add(0.5, s);
  s.X_WR = looking({0.25, -0.25, kHandHeight_m}, 0.0, 0.6);
  s.X_WH = head(0.0, 0.5);
  add(1.0, s);
}

double OperatorScript::duration_s() const { return keys_.back().t_s; }

OperatorSample OperatorScript::sample(double t_s) const {
  t_s = std::clamp(t_s, 0.0, duration_s());
  const auto next = std::upper_bound(keys_.begin(), keys_.end(), t_s,
                                     [](double t, const Key& k) { return t < k.t_s; });
  if (next == keys_.end()) return keys_.back().pose;
  const Key& b = *next;
  const Key& a = *(next - 1);
  const double s = min_jerk((t_s - a.t_s) / (b.t_s - a.t_s));
  OperatorSample out;
  out.X_WH = math::blend_head_about_pivot(a.pose.X_WH, b.pose.X_WH, s);
  out.X_WL = blend(a.pose.X_WL, b.pose.X_WL, s);
  out.X_WR = blend(a.pose.X_WR, b.pose.X_WR, s);
  out.trigger_left = a.pose.trigger_left + s * (b.pose.trigger_left - a.pose.trigger_left);
  out.trigger_right = a.pose.trigger_right + s * (b.pose.trigger_right - a.pose.trigger_right);
  return out;
}

}  // namespace egomi::capture
