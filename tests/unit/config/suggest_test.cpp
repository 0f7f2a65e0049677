// Edit distance and "did you mean" suggestions.
#include "services/config/detail/suggest.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace egomi::config::detail {
namespace {

TEST(Suggest, EditDistance) {
  EXPECT_EQ(edit_distance("", ""), 0u);
  EXPECT_EQ(edit_distance("rate_hz", "rate_hz"), 0u);
  EXPECT_EQ(edit_distance("rat_hz", "rate_hz"), 1u);
  EXPECT_EQ(edit_distance("ik_scv", "ik_svc"), 1u);  // transposition
  EXPECT_EQ(edit_distance("Rate_HZ", "rate_hz"), 0u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
}

TEST(Suggest, ClosestMatchWithinLimit) {
  const std::vector<std::string> keys = {"rate_hz", "timeout_s", "kp"};
  EXPECT_EQ(closest_match("rat_hz", keys), "rate_hz");
  EXPECT_EQ(closest_match("kd", keys), "kp");
  EXPECT_EQ(closest_match("unrelated", keys), "");
  EXPECT_EQ(closest_match("rate_hz", keys), "");
  EXPECT_EQ(did_you_mean("timeuot_s", keys), " (did you mean 'timeout_s'?)");
  EXPECT_EQ(did_you_mean("x", {}), "");
}

}  // namespace
}  // namespace egomi::config::detail
