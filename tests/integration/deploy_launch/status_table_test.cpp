// egomi_status's table (deploy/launcher/status_table.hpp): columns, loop and error summaries,
// and LOST once a service's latest health is older than stale_s.
#include <gtest/gtest.h>

#include <string>

#include "deploy/launcher/status_table.hpp"

namespace {

using namespace egomi::launch;

constexpr int64_t kSecond = 1'000'000'000;

HealthRecord record(const std::string& service, int64_t received_ns) {
  HealthRecord r;
  r.service = service;
  r.host = "robot";
  r.pid = 42;
  r.state = "ACTIVE";
  r.uptime_s = 75.0;
  r.loops = {{"neck", 249.5, 250.0, 3.125}};
  r.error_total = 12;
  r.top_error = "neck/lost_reply";
  r.top_error_count = 10;
  r.message = "neck: neck_1 (id 0x02): no reply";
  r.received_ns = received_ns;
  return r;
}

TEST(StatusTable, RowsSortedWithLoopsErrorsAndMessage) {
  const int64_t now = 100 * kSecond;
  const std::string t = format_status_table({record("neck_driver", now), record("arm_driver", now)}, now, 3.0);
  const auto first_row = t.find('\n') + 1;
  EXPECT_EQ(t.substr(0, t.find("  ")), "SERVICE");
  EXPECT_EQ(t.substr(first_row, 10), "arm_driver");
  EXPECT_NE(t.find("neck 249.5/250 3.12ms"), std::string::npos) << t;
  EXPECT_NE(t.find("12 (neck/lost_reply=10)"), std::string::npos) << t;
  EXPECT_NE(t.find("1m15s"), std::string::npos) << t;
  EXPECT_NE(t.find("neck: neck_1 (id 0x02): no reply"), std::string::npos) << t;
}

TEST(StatusTable, StaleServiceIsLostAndStaysListed) {
  const int64_t now = 100 * kSecond;
  const auto fresh = record("ik_svc", now - 2 * kSecond);
  const auto stale = record("arm_driver", now - 4 * kSecond);
  EXPECT_EQ(shown_state(fresh, now, 3.0), "ACTIVE");
  EXPECT_EQ(shown_state(stale, now, 3.0), "LOST");
  const std::string t = format_status_table({fresh, stale}, now, 3.0);
  EXPECT_NE(t.find("arm_driver  robot  42   LOST"), std::string::npos) << t;
  EXPECT_NE(t.find("ik_svc      robot  42   ACTIVE"), std::string::npos) << t;
}

TEST(StatusTable, EmptySaysSo) {
  EXPECT_NE(format_status_table({}, 0, 3.0).find("(no service seen on health yet)"), std::string::npos);
}

}  // namespace
