// ShutdownSignal: SIGTERM sent to the process is taken by the watcher, not by the default
// handler (which would kill the process and leave DDS files behind).
#include <gtest/gtest.h>

#include <signal.h>

#include "services/core/shutdown_signal.hpp"

namespace egomi {
namespace {

TEST(ShutdownSignalTest, SigtermRequestsShutdownInsteadOfKilling) {
  ShutdownSignal shutdown;
  EXPECT_FALSE(shutdown.requested());
  ASSERT_EQ(kill(getpid(), SIGTERM), 0);
  EXPECT_TRUE(shutdown.wait_for(5.0));
  EXPECT_EQ(shutdown.signal_number(), SIGTERM);
}

TEST(ShutdownSignalTest, RequestWakesWaiters) {
  ShutdownSignal shutdown;
  EXPECT_FALSE(shutdown.wait_for(0.01));
  shutdown.request();
  EXPECT_TRUE(shutdown.wait_for(5.0));
  EXPECT_EQ(shutdown.signal_number(), 0);
}

}  // namespace
}  // namespace egomi
