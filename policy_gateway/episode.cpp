// Episodes for the replay server: see episode.hpp.
#include "policy_gateway/episode.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "services/math/relative.hpp"
#include "services/math/se3.hpp"

namespace egomi::gateway {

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
    s.X_WH.translation() = Eigen::Vector3d(0.1, 0.0, 1.45);
    s.X_WH.linear() = math::yaw_rotation(0.5 * std::sin(phase));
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
