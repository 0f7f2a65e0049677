// The topic graph of docs/architecture.md in one place: relative names (the node adds the
// configured prefix, default "egomi/"), message type and QoS profile of every topic.
#pragma once

#include <string>
#include <string_view>

#include "services/dds/qos.hpp"

namespace egomi::dds::topics {

inline constexpr std::string_view kCameraHead = "camera/head";                // ImageHd
inline constexpr std::string_view kCameraWristLeft = "camera/wrist_left";     // ImageVga
inline constexpr std::string_view kCameraWristRight = "camera/wrist_right";   // ImageVga
inline constexpr std::string_view kVrFrame = "vr/frame";                      // VrFrame
inline constexpr std::string_view kStateEe = "state/ee";                      // EeState
inline constexpr std::string_view kTargetEe = "target/ee";                    // EeTarget
inline constexpr std::string_view kSparksKeyframes = "sparks/keyframes";      // KeyframeSet
inline constexpr std::string_view kHealth = "health";                         // Health
inline constexpr std::string_view kEStop = "system/estop";                    // EStop
inline constexpr std::string_view kPrompt = "policy/prompt";                  // Prompt
inline constexpr std::string_view kReset = "system/reset";                    // DriverReset
inline constexpr std::string_view kRecorderControl = "recorder/control";      // RecorderCommand

// Joint groups: joints/{group}/state (JointState), joints/{group}/command (JointCommand).
inline constexpr std::string_view kJointGroups[] = {"torso", "arm_left", "arm_right", "neck"};
inline std::string joint_state(std::string_view group) {
  return "joints/" + std::string(group) + "/state";
}
inline std::string joint_command(std::string_view group) {
  return "joints/" + std::string(group) + "/command";
}

// Grippers: gripper/{side}/command (GripperCommand), gripper/{side}/state (GripperState).
inline constexpr std::string_view kSides[] = {"left", "right"};
inline std::string gripper_command(std::string_view side) {
  return "gripper/" + std::string(side) + "/command";
}
inline std::string gripper_state(std::string_view side) {
  return "gripper/" + std::string(side) + "/state";
}

}  // namespace egomi::dds::topics
