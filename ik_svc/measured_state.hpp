// MeasuredState: the latest measured joints of the four groups and both gripper closures,
// written by DDS reader callbacks and read by the solver and FK threads.
//
// Threading: every method takes one short lock; safe from any thread. Before the first
// JointState of a group arrives, has() is false for it and snapshot() reports it missing.
#pragma once

#include <array>
#include <cstdint>
#include <mutex>
#include <string_view>

#include <Eigen/Core>

namespace egomi::ik {

enum class Group { kTorso = 0, kArmLeft = 1, kArmRight = 2, kNeck = 3 };
inline constexpr std::array<std::string_view, 4> kGroupNames = {"torso", "arm_left", "arm_right", "neck"};
inline constexpr std::array<int, 4> kGroupSizes = {6, 7, 7, 6};

struct MeasuredSnapshot {
  std::array<Eigen::VectorXd, 4> q;          // rad, per group
  std::array<int64_t, 4> stamp_ns{};         // measurement time, 0 = never received
  std::array<uint64_t, 4> updates{};         // how many states have been stored
  double grip_left = 0.0, grip_right = 0.0;  // 0 open .. 1 closed (0 before any state)
  bool has(Group g) const { return stamp_ns[static_cast<std::size_t>(g)] != 0; }
  /// Body q (20): torso, left arm, right arm.
  Eigen::VectorXd body_q() const;
};

class MeasuredState {
 public:
  MeasuredState();
  /// Stores positions (rad) of a group; false (nothing stored) when count or a value is bad.
  bool set_joints(Group g, const double* position_rad, int count, int64_t stamp_ns);
  /// Stores a gripper closure; false when it is not finite.
  bool set_grip(bool left, double closure);
  MeasuredSnapshot snapshot() const;

 private:
  mutable std::mutex mutex_;
  MeasuredSnapshot state_;
};

}  // namespace egomi::ik
