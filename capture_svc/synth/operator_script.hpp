// The scripted operator of `./egomi synth`: what a human demonstrator's head and hands do
// during one of the paper's tasks, as a deterministic function of time and seed, so that raw
// episodes can be produced without a person (through the real recorder and the simulated
// cameras) to test the conversion pipeline and the policy stack end to end.
//
// Tasks (world frame = robot base frame: z up, x forward; the operator stands at the origin
// facing +x, the table in front, a side table to the left):
//   kTabletopTransfer  scan the table, the right hand picks a can, hands it to the left
//                      hand, the left hand drops it in the left bin;
//   kMemory            look left at the side table (a can of some colour stands there),
//                      look back, the right hand picks the can of that colour from the table
//                      and drops it in the right bin.
// The head turns as a person's does, about a neck pivot 9 cm behind and 7 cm below the eyes
// (services/math/head_pivot.hpp), so the head camera translates as it turns; it pitches down
// to look at what the hands reach for and place, and no head move peaks above
// kSynthHeadPeak_rad_per_s (the memory task's look left is that fast).
// The seed jitters object positions (a few cm), durations (±10 %) and the hands' paths; the
// same seed gives the same episode to the bit.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace egomi::capture {

enum class SynthTask { kTabletopTransfer, kMemory };
const char* task_name(SynthTask task);  // "tabletop_transfer", "memory"

// The fastest head turn of the scripts (peak angular speed, rad/s): a person's quick look
// aside. Every key is made long enough for its head move to stay at or below it.
inline constexpr double kSynthHeadPeak_rad_per_s = 2.0;

// Where things are, world frame, metres; the defaults are capture_svc/camera's TabletopScene
// (synth builds the layout from that scene's boxes).
struct SceneLayout {
  Eigen::Vector3d neck_pivot_W{0.0, 0.0, 1.38};  // the operator's head turns about it
  double table_height_m = 0.75;
  Eigen::Vector3d table_center_W{0.65, 0.0, 0.75};
  Eigen::Vector3d side_table_center_W{0.0, 1.0, 0.70};
  Eigen::Vector3d bin_left_W{0.75, 0.3, 0.75};
  Eigen::Vector3d bin_right_W{0.75, -0.3, 0.75};
  std::vector<Eigen::Vector3d> cans_W;        // on the table, base of each can
  std::vector<std::string> can_colours;       // one per can ("red", "green", ...)
  Eigen::Vector3d side_can_W{0.0, 1.0, 0.70};
  std::string side_can_colour = "red";
};

// One instant of the operator. Poses are world-frame: X_WH the head camera (eye) pose, X_WL and
// X_WR the grip poses of the left and right controllers; triggers 0 (open) .. 1 (closed).
struct OperatorSample {
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_WL = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_WR = Eigen::Isometry3d::Identity();
  double trigger_left = 0.0;
  double trigger_right = 0.0;
};

class OperatorScript {
 public:
  // A scene of its own (three cans, jittered by the seed).
  OperatorScript(SynthTask task, uint32_t seed);
  // The given scene (the simulated cameras' layout); it needs at least one can, and for the
  // memory task a table can whose colour is the side can's.
  OperatorScript(SynthTask task, uint32_t seed, SceneLayout scene);

  SynthTask task() const { return task_; }
  uint32_t seed() const { return seed_; }
  const SceneLayout& scene() const { return scene_; }
  const std::string& prompt() const { return prompt_; }  // the task's language instruction
  double duration_s() const;
  // The operator at t_s since the episode's start, clamped to [0, duration_s()].
  OperatorSample sample(double t_s) const;

 private:
  struct Key {
    double t_s;
    OperatorSample pose;
  };
  // Appends a key dt_s (scaled by the seed's pace) after the last, or later if the head's move
  // to it would peak above head_peak_rad_per_s (a minimum-jerk move through angle A over T
  // peaks at 1.875 A / T).
  void add(double dt_s, const OperatorSample& pose, double head_peak_rad_per_s = kSynthHeadPeak_rad_per_s);
  Eigen::Isometry3d head(double yaw_rad, double pitch_rad) const;  // about the neck pivot
  Eigen::Isometry3d head_looking_at(const Eigen::Vector3d& p_WT) const;
  OperatorSample last() const { return keys_.back().pose; }
  void build(std::mt19937& rng);
  void grasp_with_right(OperatorSample& s, const Eigen::Vector3d& can, double approach_s);
  void build_transfer();
  void build_memory();

  SynthTask task_;
  uint32_t seed_;
  SceneLayout scene_;
  std::string prompt_;
  std::vector<Key> keys_;
  double time_scale_ = 1.0;
};

}  // namespace egomi::capture
