// RobotReadiness: the gateway's gate on the drivers' health, on a stepped clock.
#include <gtest/gtest.h>

#include "policy_gateway/robot_readiness.hpp"

namespace egomi::gateway {
namespace {

constexpr int64_t kS = 1'000'000'000;

TEST(RobotReadinessTest, ReadyOnlyOnceEveryDriverReportsActive) {
  RobotReadiness r({"arm_driver", "neck_driver"}, 3.0);
  EXPECT_FALSE(r.ready(0));
  EXPECT_EQ(r.waiting_for(0), "arm_driver, neck_driver");
  r.update("arm_driver", true, 1 * kS);
  r.update("neck_driver", false, 1 * kS);  // homing: INACTIVE
  EXPECT_FALSE(r.ready(1 * kS));
  EXPECT_EQ(r.waiting_for(1 * kS), "neck_driver");
  r.update("ik_svc", true, 1 * kS);  // not waited for: no effect
  r.update("neck_driver", true, 2 * kS);
  EXPECT_TRUE(r.ready(2 * kS));
  EXPECT_EQ(r.waiting_for(2 * kS), "");
}

TEST(RobotReadinessTest, ADriverInErrorOrSilentIsNotReadyAgain) {
  RobotReadiness r({"neck_driver"}, 3.0);
  r.update("neck_driver", true, 10 * kS);
  EXPECT_TRUE(r.ready(12 * kS));
  EXPECT_FALSE(r.ready(13 * kS + 1));  // no health for more than 3 s
  r.update("neck_driver", true, 14 * kS);
  EXPECT_TRUE(r.ready(14 * kS));
  r.update("neck_driver", false, 15 * kS);  // ERROR
  EXPECT_FALSE(r.ready(15 * kS));
}

TEST(RobotReadinessTest, NothingToWaitForIsReady) {
  const RobotReadiness r({}, 3.0);
  EXPECT_TRUE(r.ready(0));
}

}  // namespace
}  // namespace egomi::gateway
