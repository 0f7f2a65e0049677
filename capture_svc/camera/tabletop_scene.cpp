// TabletopScene: see tabletop_scene.hpp.
#include "capture_svc/camera/tabletop_scene.hpp"

#include <cmath>
#include <random>

namespace egomi::camera {

namespace {

SceneBox box(std::string name, Eigen::Vector3d p, Eigen::Vector3d size, cv::Vec3b rgb, int layer,
             double yaw_rad = 0.0) {
  return SceneBox{std::move(name), p, size, yaw_rad, rgb, layer};
}

// A table: top slab with its upper face at top_z_m over [x0, x1] x [y0, y1], and four legs.
void add_table(TabletopScene& scene, const std::string& name, double x0, double x1, double y0, double y1,
               double top_z_m, cv::Vec3b top_rgb, cv::Vec3b leg_rgb) {
  constexpr double kTopThickness = 0.04;
  constexpr double kLeg = 0.05;
  scene.add(box(name + "_top", {(x0 + x1) / 2, (y0 + y1) / 2, top_z_m - kTopThickness / 2},
                {x1 - x0, y1 - y0, kTopThickness}, top_rgb, 3));
  const double leg_h = top_z_m - kTopThickness;
  int i = 0;
  for (double x : {x0 + kLeg, x1 - kLeg}) {
    for (double y : {y0 + kLeg, y1 - kLeg}) {
      scene.add(box(name + "_leg" + std::to_string(i++), {x, y, leg_h / 2}, {kLeg, kLeg, leg_h}, leg_rgb, 2));
    }
  }
}

}  // namespace

TabletopScene TabletopScene::make_default(uint64_t seed) {
  TabletopScene scene;
  // Room: floor, back wall, left and right walls.
  scene.add(box("floor", {1.0, 0.0, -0.01}, {8.0, 8.0, 0.02}, {110, 110, 105}, 0));
  scene.add(box("wall_back", {3.0, 0.0, 1.5}, {0.05, 6.0, 3.0}, {170, 190, 205}, 1));
  scene.add(box("wall_left", {0.5, 2.2, 1.5}, {5.0, 0.05, 3.0}, {205, 195, 160}, 1));
  scene.add(box("wall_right", {0.5, -2.2, 1.5}, {5.0, 0.05, 3.0}, {160, 200, 170}, 1));
  // Main table and the side table to the operator's left.
  constexpr double kTableTop = 0.75;
  add_table(scene, "table", 0.35, 1.05, -0.6, 0.6, kTableTop, {150, 105, 60}, {80, 60, 40});
  constexpr double kSideTop = 0.70;
  add_table(scene, "side_table", -0.3, 0.3, 0.75, 1.25, kSideTop,
            {kSideTableRgb[0], kSideTableRgb[1], kSideTableRgb[2]}, {90, 30, 90});
  // Bins on the table.
  scene.add(box("bin_left", {0.75, 0.3, kTableTop + 0.05}, {0.3, 0.25, 0.1}, {40, 70, 200}, 4));
  scene.add(box("bin_right", {0.75, -0.3, kTableTop + 0.05}, {0.3, 0.25, 0.1}, {40, 160, 60}, 4));
  // Cans (boxes of a can's size), jittered by the seed.
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.04, 0.04);
  std::uniform_real_distribution<double> yaw(0.0, M_PI);
  const Eigen::Vector3d can_size(0.066, 0.066, 0.12);
  const struct {
    const char* name;
    double x, y;
    cv::Vec3b rgb;
  } cans[] = {{"can_red", 0.50, 0.10, {210, 30, 30}},
              {"can_yellow", 0.55, -0.08, {230, 210, 40}},
              {"can_orange", 0.48, -0.30, {240, 130, 20}},
              {"can_white", 0.45, 0.36, {235, 235, 235}}};
  for (const auto& c : cans) {
    const double x = c.x + jitter(rng);
    const double y = c.y + jitter(rng);
    scene.add(box(c.name, {x, y, kTableTop + can_size.z() / 2}, can_size, c.rgb, 4, yaw(rng)));
  }
  scene.add(box("can_side", {0.0, 1.0, kSideTop + can_size.z() / 2}, can_size, {30, 200, 220}, 4, yaw(rng)));
  return scene;
}

}  // namespace egomi::camera
