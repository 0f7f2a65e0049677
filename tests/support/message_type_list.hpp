// The list of every topic type as GoogleTest type parameters, for typed tests that must
// cover each of them (the loopback test, the plain-layout test).
#pragma once

#include <gtest/gtest.h>

#include "tests/support/sample_messages.hpp"

namespace egomi::testing {

using AllMessageTypes =
    ::testing::Types<msg::EeState, msg::EeTarget, msg::JointState, msg::JointCommand,
                     msg::GripperCommand, msg::GripperState, msg::VrFrame, msg::ImageVga,
                     msg::ImageHd, msg::KeyframeSet, msg::Health, msg::EStop,
                     msg::Prompt, msg::DriverReset, msg::RecorderCommand>;

}  // namespace egomi::testing
