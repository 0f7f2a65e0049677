// Episodes for the replay server: see episode.hpp.
#include "policy_gateway/episode.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "services/math/head_pivot.hpp"
#include "services/math/relative.hpp"

namespace egomi::gateway {

namespace {

// The synthetic demonstration's head: a person at the robot's place turning the head about
// the neck pivot (services/math/head_pivot.hpp), so the eyes translate as a human's do.
const Eigen::Vector3d kNeckPivot_W(0.0, 0.0, 1.38);

constexpr double kDeg = M_PI / 180.0;
// A minimum-jerk move through angle A over T seconds peaks at kMinJerkPeakFactor * A / T.
constexpr double kMinJerkPeakFactor = 1.875;

// One key pose of the head and how it is reached: a minimum-jerk move from the previous key
// whose duration makes its peak angular speed `peak_rad_per_s`, then held for `hold_s`.
struct HeadKey {
  double yaw_deg;
  double pitch_down_deg;
  double roll_deg;
  Eigen::Vector3d lean_W;  // the pivot's offset from kNeckPivot_W (leaning over the table)
  double peak_rad_per_s;
  double hold_s;
};

// At rest: looking forward and 30 degrees down at the table, where the head spends most of
// the 20 s. The script: a fast look left at a side table (as the memory task does), back to
// the table, a look to the right, down close over the hands, up above the horizon, back, and
// a slow glance across the table; the last key is the rest pose, so the looped episode
// closes on its first frame.
const HeadKey kRestKey{0.0, 30.0, 0.0, Eigen::Vector3d::Zero(), 0.0, 1.0};  // the start: no move
const HeadKey kHeadScript[] = {
    {90.0, 25.0, 6.0, Eigen::Vector3d::Zero(), 2.0, 1.0},
    {0.0, 35.0, 0.0, {0.02, 0.0, -0.005}, 1.2, 0.8},
    {-45.0, 30.0, -5.0, {0.01, 0.0, 0.0}, 1.5, 0.8},
    {-10.0, 45.0, 0.0, {0.045, 0.0, -0.015}, 1.0, 1.5},
    {0.0, -10.0, 3.0, Eigen::Vector3d::Zero(), 1.5, 0.6},
    {0.0, 30.0, 0.0, Eigen::Vector3d::Zero(), 1.2, 1.0},
    {20.0, 35.0, 2.0, {0.01, 0.0, 0.0}, 0.6, 0.5},
    {0.0, 30.0, 0.0, Eigen::Vector3d::Zero(), 0.6, 0.0},
};

Eigen::Isometry3d head_pose(const HeadKey& k) {
  return math::head_pose_about_pivot(kNeckPivot_W + k.lean_W, k.yaw_deg * kDeg, k.pitch_down_deg * kDeg,
                                     k.roll_deg * kDeg);
}

double min_jerk(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
}

// The head camera pose X_WH at t_s from the start; the rest pose after the script's end.
Eigen::Isometry3d synthetic_head_W(double t_s) {
  Eigen::Isometry3d from = head_pose(kRestKey);
  double t0_s = kRestKey.hold_s;
  for (const HeadKey& k : kHeadScript) {
    const Eigen::Isometry3d to = head_pose(k);
    const double angle_rad = Eigen::AngleAxisd(from.linear().transpose() * to.linear()).angle();
    const double move_s = kMinJerkPeakFactor * angle_rad / k.peak_rad_per_s;
    if (t_s < t0_s) return from;
    if (t_s < t0_s + move_s) return math::blend_head_about_pivot(from, to, min_jerk((t_s - t0_s) / move_s));
    t0_s += move_s + k.hold_s;
    from = to;
  }
  return from;
}

}  // namespace

Episode Episode::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("episode " + path + ": cannot open");
  Episode e;
  std::string line;
  int line_no = 0;
  bool have_fps = false;
  while (std::getline(in, line)) {
    ++line_no;
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream ls(line);
    const auto where = [&] { return "episode " + path + ":" + std::to_string(line_no) + ": "; };
    if (line.compare(first, 4, "fps ") == 0) {
      std::string word;
      ls >> word >> e.fps_;
      if (!ls || !(e.fps_ > 0.0)) throw std::runtime_error(where() + "bad fps line");
      have_fps = true;
      continue;
    }
    if (line.compare(first, 13, "rot6d_layout ") == 0) {
      std::string word;
      std::string value;
      ls >> word >> value;
      try {
        e.layout_ = math::parse_rot6d_layout(value);
      } catch (const std::exception& ex) {
        throw std::runtime_error(where() + ex.what());
      }
      continue;
    }
    math::EeVector v;
    for (int i = 0; i < math::kEeDim; ++i) {
      if (!(ls >> v[i]) || !std::isfinite(v[i])) {
        throw std::runtime_error(where() + "expected 29 finite numbers, value " +
                                 std::to_string(i) + " is missing or bad");
      }
    }
    std::string extra;
    if (ls >> extra) throw std::runtime_error(where() + "more than 29 values");
    e.frames_W_.push_back(v);
  }
  if (!have_fps) throw std::runtime_error("episode " + path + ": no 'fps' line");
  if (e.frames_W_.empty()) throw std::runtime_error("episode " + path + ": no frames");
  try {
    e.finish();
  } catch (const std::exception& ex) {
    throw std::runtime_error("episode " + path + ": " + ex.what());
  }
  return e;
}

Episode Episode::synthetic(math::Rot6dLayout layout) {
  Episode e;
  e.layout_ = layout;
  e.fps_ = 25.0;
  const double period_s = 4.0;
  const double radius_m = 0.08;
  for (int i = 0; i < 500; ++i) {
    const double phase = 2.0 * M_PI * (i / e.fps_) / period_s;
    math::EeSample s;
    s.X_WL.translation() = Eigen::Vector3d(0.45, 0.25 + radius_m * std::cos(phase),
                                           0.9 + radius_m * std::sin(phase));
    s.X_WR.translation() = Eigen::Vector3d(0.45, -0.25 + radius_m * std::cos(phase),
                                           0.9 - radius_m * std::sin(phase));
    s.X_WL.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
    s.X_WR.linear() = s.X_WL.linear();
    s.X_WH = synthetic_head_W(i / e.fps_);
    s.grip_left = 0.5 + 0.5 * std::sin(phase);
    s.grip_right = 0.5 - 0.5 * std::sin(phase);
    e.frames_W_.push_back(math::pack_ee(s, layout));
  }
  e.finish();
  return e;
}

void Episode::finish() {
  frames_rel_.clear();
  for (std::size_t i = 0; i < frames_W_.size(); ++i) {
    frames_rel_.push_back(math::to_relative_input(frames_W_[i], layout_));
  }
}

math::EeChunk Episode::chunk_at(std::size_t i, int horizon) const {
  math::EeChunk abs(horizon, math::kEeDim);
  for (int k = 0; k < horizon; ++k) {
    const std::size_t j = std::min(i + static_cast<std::size_t>(k), frames_W_.size() - 1);
    abs.row(k) = frames_W_[j].transpose();
  }
  return math::chunk_to_relative(abs, frames_W_[i], layout_);
}

std::size_t Episode::nearest_frame(const math::EeVector& state_rel) const {
  std::size_t best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < frames_rel_.size(); ++i) {
    const double d = (frames_rel_[i] - state_rel).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  return best;
}

}  // namespace egomi::gateway
