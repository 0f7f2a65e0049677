// Deterministic sample messages of every topic type, for tests that check a message crosses
// processes intact: both sides build make_sample<T>(seed) and compare with operator==.
// Every field is set from the seed (strings, arrays, bounded sequences, image bytes), so a
// field lost or reordered on the way shows up as a mismatch.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "egomi_msgs/EStop.h"
#include "egomi_msgs/EndEffector.h"
#include "egomi_msgs/Gripper.h"
#include "egomi_msgs/Health.h"
#include "egomi_msgs/Image.h"
#include "egomi_msgs/Joints.h"
#include "egomi_msgs/Prompt.h"
#include "egomi_msgs/Reset.h"
#include "egomi_msgs/Recorder.h"
#include "egomi_msgs/Sparks.h"
#include "egomi_msgs/Vr.h"

namespace egomi::testing {

namespace msg = egomi::msg;

template <class T>
T make_sample(uint32_t seed);

// Calls fn.template operator()<T>(type_name) for every topic type.
template <class Fn>
void for_each_message_type(Fn&& fn) {
  fn.template operator()<egomi::msg::EeState>("EeState");
  fn.template operator()<egomi::msg::EeTarget>("EeTarget");
  fn.template operator()<egomi::msg::JointState>("JointState");
  fn.template operator()<egomi::msg::JointCommand>("JointCommand");
  fn.template operator()<egomi::msg::GripperCommand>("GripperCommand");
  fn.template operator()<egomi::msg::GripperState>("GripperState");
  fn.template operator()<egomi::msg::VrFrame>("VrFrame");
  fn.template operator()<egomi::msg::ImageVga>("ImageVga");
  fn.template operator()<egomi::msg::ImageHd>("ImageHd");
  fn.template operator()<egomi::msg::KeyframeSet>("KeyframeSet");
  fn.template operator()<egomi::msg::Health>("Health");
  fn.template operator()<egomi::msg::EStop>("EStop");
  fn.template operator()<egomi::msg::Prompt>("Prompt");
  fn.template operator()<egomi::msg::DriverReset>("DriverReset");
  fn.template operator()<egomi::msg::RecorderCommand>("RecorderCommand");
}

}  // namespace egomi::testing
