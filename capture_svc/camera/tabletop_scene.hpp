// TabletopScene: the simulated camera's world, a room with the operator's workspace built
// from coloured boxes in the robot world frame W (z up, x forward, y left, metres; the robot
// base at the origin, the operator's head near (0.1, 0, 1.45)).
//
//   floor and three walls (back +x, left +y, right -y)    layers 0 and 1
//   main table in front: top at z 0.75, x 0.35..1.05, y -0.6..0.6, four legs
//   two bins on the table (blue at y +0.3, green at y -0.3)
//   cans on the table (red, yellow, orange, white), positions jittered by the seed
//   a side table to the operator's left (+y, magenta top kSideTableRgb), x -0.3..0.3,
//   y 0.75..1.25, top at z 0.70, with a cyan can on it (outside the default head view,
//   in view once the head turns about 1 rad left)
//
// The layer orders painting (RenderScene: lower layers first, then far-to-near within a
// layer): floor, walls, furniture legs, furniture tops, objects on them. Seen from above the
// table (every head and wrist pose of the task) that order is the visibility order.
// Deterministic: the same seed gives the same scene.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace egomi::camera {

struct SceneBox {
  std::string name;
  Eigen::Vector3d p_WB;     // centre of the box in W (m)
  Eigen::Vector3d size_m;   // full extent along the box's x, y, z (m)
  double yaw_rad = 0.0;     // rotation of the box about W's z
  cv::Vec3b rgb;            // base colour; faces are shaded by a fixed light
  int layer = 0;
};

class TabletopScene {
 public:
  static constexpr uint8_t kSideTableRgb[3] = {200, 40, 200};  // magenta

  // The scene above with the cans jittered by `seed` (within +-4 cm, yaw any).
  static TabletopScene make_default(uint64_t seed);

  void add(SceneBox box) { boxes_.push_back(std::move(box)); }
  const std::vector<SceneBox>& boxes() const { return boxes_; }

 private:
  std::vector<SceneBox> boxes_;
};

}  // namespace egomi::camera
