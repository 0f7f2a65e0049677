// finish(): keys nothing read, at the top of a section, nested, inside list elements, all
// reported in one error with their paths, lines and suggestions.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "services/config/config.hpp"
#include "tests/unit/config/test_support.hpp"

namespace egomi::config {
namespace {

using testing::error_of;
using ::testing::HasSubstr;

TEST(UnknownKeys, TopLevelOfSectionWithSuggestion) {
  const Section s = Section::from_string("rat_hz: 5\n", "robot.yaml", "ik_svc");
  EXPECT_DOUBLE_EQ(s.get<double>("rate_hz", 100), 100.0);
  const ConfigError e = error_of([&] { s.finish(); });
  EXPECT_EQ(std::string(e.what()),
            "robot.yaml:1: unknown key 'ik_svc.rat_hz' (did you mean 'rate_hz'?)");
  EXPECT_EQ(e.key(), "ik_svc.rat_hz");
  EXPECT_EQ(e.line(), 1);
}

TEST(UnknownKeys, NestedWithSuggestion) {
  const std::string yaml =
      "gain: 1\n"
      "body:\n"
      "  frame: base\n"
      "  rat_hz: 5\n";
  const Section s = Section::from_string(yaml, "robot.yaml", "ik_svc");
  s.require<int>("gain");
  const Section body = s.child("body");
  body.require<std::string>("frame");
  body.get<double>("rate_hz", 100);
  EXPECT_EQ(std::string(error_of([&] { s.finish(); }).what()),
            "robot.yaml:4: unknown key 'ik_svc.body.rat_hz' (did you mean 'rate_hz'?)");
  EXPECT_EQ(std::string(error_of([&] { body.finish(); }).what()),
            "robot.yaml:4: unknown key 'ik_svc.body.rat_hz' (did you mean 'rate_hz'?)");
}

TEST(UnknownKeys, InsideListElement) {
  const std::string yaml =
      "arms:\n"
      "  - name: left\n"
      "    can_id: 1\n"
      "  - name: right\n"
      "    can_di: 2\n";
  const Section s = Section::from_string(yaml, "robot.yaml", "arm_driver");
  for (const Section& arm : s.children("arms")) {
    arm.require<std::string>("name");
    arm.get<int>("can_id", 0);
  }
  const ConfigError e = error_of([&] { s.finish(); });
  EXPECT_EQ(std::string(e.what()),
            "robot.yaml:5: unknown key 'arm_driver.arms[1].can_di' (did you mean 'can_id'?)");
}

TEST(UnknownKeys, AllReportedInOneErrorInLineOrder) {
  const std::string yaml =
      "rate_hz: 5\n"
      "tiemout_s: 1\n"
      "body:\n"
      "  kp: 1\n"
      "  kdd: 2\n"
      "zzz_unrelated: 3\n";
  const Section s = Section::from_string(yaml, "robot.yaml", "ik_svc");
  s.require<double>("rate_hz");
  s.get<double>("timeout_s", 1.0);
  const Section body = s.child("body");
  body.require<double>("kp");
  body.get<double>("kd", 0.0);
  const ConfigError e = error_of([&] { s.finish(); });
  EXPECT_EQ(std::string(e.what()),
            "robot.yaml:2: unknown key 'ik_svc.tiemout_s' (did you mean 'timeout_s'?)\n"
            "robot.yaml:5: unknown key 'ik_svc.body.kdd' (did you mean 'kd'?)\n"
            "robot.yaml:6: unknown key 'ik_svc.zzz_unrelated'");
  ASSERT_EQ(e.issues().size(), 3u);
  EXPECT_EQ(e.issues()[1].key, "ik_svc.body.kdd");
  EXPECT_EQ(e.issues()[2].line, 6);
}

TEST(UnknownKeys, UnopenedChildIsUnknown) {
  const Section s = Section::from_string("limits:\n  v_max: 1\n", "robot.yaml", "svc");
  EXPECT_EQ(std::string(error_of([&] { s.finish(); }).what()),
            "robot.yaml:1: unknown key 'svc.limits'");
}

TEST(UnknownKeys, HasAloneDoesNotConsume) {
  const Section s = Section::from_string("gripper: true\n", "robot.yaml", "svc");
  EXPECT_TRUE(s.has("gripper"));
  EXPECT_THAT(error_of([&] { s.finish(); }).what(), HasSubstr("unknown key 'svc.gripper'"));
}

TEST(UnknownKeys, FullyReadSectionFinishes) {
  const Section s = Section::from_string("a: 1\nb: [1, 2]\nc: {d: x}\n", "robot.yaml", "svc");
  s.require<int>("a");
  s.require<std::vector<int>>("b");
  s.child("c").require<std::string>("d");
  EXPECT_NO_THROW(s.finish());
  EXPECT_NO_THROW(s.finish());
}

}  // namespace
}  // namespace egomi::config
