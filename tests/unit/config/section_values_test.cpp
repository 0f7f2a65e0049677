// Typed reads: each supported type, int-as-float, type mismatches with line numbers,
// missing keys, defaults, ranges, arrays and enum choices.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "services/config/config.hpp"
#include "tests/unit/config/test_support.hpp"

namespace egomi::config {
namespace {

using testing::error_of;
using ::testing::HasSubstr;

Section ik_body(const std::string& body_yaml) {
  return Section::from_string("body:\n" + body_yaml, "robot.yaml", "ik_svc").child("body");
}

TEST(SectionValues, ReadsEveryScalarType) {
  const Section s = Section::from_string(
      "enabled: true\n"
      "off: False\n"
      "count: -42\n"
      "big: 9000000000\n"
      "can_id: 0x1F\n"
      "mode: 0o17\n"
      "port: 8080\n"
      "rate_hz: 250.5\n"
      "tiny: 1e-3\n"
      "limit: -.inf\n"
      "name: left_arm\n"
      "quoted: '42'\n",
      "robot.yaml", "svc");
  EXPECT_TRUE(s.require<bool>("enabled"));
  EXPECT_FALSE(s.require<bool>("off"));
  EXPECT_EQ(s.require<int>("count"), -42);
  EXPECT_EQ(s.require<std::int64_t>("big"), 9000000000);
  EXPECT_EQ(s.require<std::uint32_t>("can_id"), 0x1Fu);
  EXPECT_EQ(s.require<std::uint8_t>("mode"), 15);
  EXPECT_EQ(s.require<std::uint16_t>("port"), 8080);
  EXPECT_DOUBLE_EQ(s.require<double>("rate_hz"), 250.5);
  EXPECT_DOUBLE_EQ(s.require<double>("tiny"), 1e-3);
  EXPECT_EQ(s.require<double>("limit"), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(s.require<std::string>("name"), "left_arm");
  EXPECT_EQ(s.require<std::string>("quoted"), "42");
  EXPECT_NO_THROW(s.finish());
}

TEST(SectionValues, ReadsLists) {
  const Section s = Section::from_string(
      "q_home_rad: [0, 0.5, -1.25]\n"
      "ids: [1, 2, 3]\n"
      "frames:\n  - base\n  - tool\n"
      "empty: []\n",
      "robot.yaml", "svc");
  EXPECT_EQ(s.require<std::vector<double>>("q_home_rad"), (std::vector<double>{0, 0.5, -1.25}));
  EXPECT_EQ(s.require<std::vector<std::int64_t>>("ids"), (std::vector<std::int64_t>{1, 2, 3}));
  EXPECT_EQ(s.require<std::vector<std::string>>("frames"),
            (std::vector<std::string>{"base", "tool"}));
  EXPECT_TRUE(s.require<std::vector<double>>("empty").empty());
}

TEST(SectionValues, AcceptsIntForFloat) {
  EXPECT_DOUBLE_EQ(ik_body("  rate_hz: 100\n").require<double>("rate_hz"), 100.0);
}

TEST(SectionValues, RejectsStringForFloatWithLine) {
  const Section body = ik_body("  gain: 1\n  rate_hz: fast\n");
  const ConfigError e = error_of([&] { body.require<double>("rate_hz"); });
  EXPECT_EQ(std::string(e.what()),
            "robot.yaml:3: key 'ik_svc.body.rate_hz': expected a float, found string 'fast'");
  EXPECT_EQ(e.file(), "robot.yaml");
  EXPECT_EQ(e.key(), "ik_svc.body.rate_hz");
  EXPECT_EQ(e.line(), 3);
}

TEST(SectionValues, RejectsQuotedNumberAndBoolForFloat) {
  const Section s = ik_body("  a: '5'\n  b: true\n");
  EXPECT_THAT(
      error_of([&] { s.require<double>("a"); }).what(),
      HasSubstr("key 'ik_svc.body.a': expected a float, found string '5' (remove the quotes)"));
  EXPECT_THAT(error_of([&] { s.require<double>("b"); }).what(),
              HasSubstr("robot.yaml:3: key 'ik_svc.body.b': expected a float, found bool 'true'"));
}

TEST(SectionValues, BoolAndStringDoNotMix) {
  const Section s = ik_body("  enabled: yes\n  frame: true\n  id: 7\n");
  EXPECT_EQ(std::string(error_of([&] { s.require<bool>("enabled"); }).what()),
            "robot.yaml:2: key 'ik_svc.body.enabled': expected a bool, found string 'yes' "
            "(write true or false)");
  EXPECT_EQ(std::string(error_of([&] { s.require<std::string>("frame"); }).what()),
            "robot.yaml:3: key 'ik_svc.body.frame': expected a string, found bool 'true' "
            "(quote it to make it a string)");
  EXPECT_THAT(error_of([&] { s.require<std::string>("id"); }).what(),
              HasSubstr("expected a string, found int '7'"));
}

TEST(SectionValues, RejectsFloatForIntAndOutOfRange) {
  const Section s = ik_body("  a: 2.5\n  b: 300\n  c: -1\n  d: 99999999999999999999\n");
  EXPECT_THAT(error_of([&] { s.require<int>("a"); }).what(),
              HasSubstr("key 'ik_svc.body.a': expected an int in [-2147483648, 2147483647], "
                        "found float '2.5'"));
  EXPECT_THAT(error_of([&] { s.require<std::uint8_t>("b"); }).what(),
              HasSubstr("robot.yaml:3: key 'ik_svc.body.b': expected an int in [0, 255], found "
                        "int '300' (out of range)"));
  EXPECT_THAT(error_of([&] { s.require<std::uint64_t>("c"); }).what(),
              HasSubstr("expected an int >= 0, found int '-1' (out of range)"));
  EXPECT_THAT(error_of([&] { s.require<std::int64_t>("d"); }).what(),
              HasSubstr("expected an int, found int '99999999999999999999' (out of range)"));
}

TEST(SectionValues, RejectsNullNanAndContainers) {
  const Section s = ik_body("  a:\n  b: .nan\n  c: [1]\n  d: {x: 1}\n");
  EXPECT_THAT(error_of([&] { s.require<double>("a"); }).what(),
              HasSubstr("robot.yaml:2: key 'ik_svc.body.a': expected a float, found null"));
  EXPECT_THAT(error_of([&] { s.require<double>("b"); }).what(),
              HasSubstr("found float '.nan' (NaN is not allowed)"));
  EXPECT_THAT(error_of([&] { s.require<double>("c"); }).what(),
              HasSubstr("expected a float, found a list"));
  EXPECT_THAT(error_of([&] { s.require<std::vector<double>>("d"); }).what(),
              HasSubstr("expected a list of floats, found a map"));
}

TEST(SectionValues, ListElementErrorNamesIndexAndLine) {
  const Section s = ik_body("  q_rad:\n    - 0.1\n    - oops\n");
  const ConfigError e = error_of([&] { s.require<std::vector<double>>("q_rad"); });
  EXPECT_EQ(std::string(e.what()),
            "robot.yaml:4: key 'ik_svc.body.q_rad[1]': expected a float, found string 'oops'");
  EXPECT_EQ(e.key(), "ik_svc.body.q_rad[1]");
}

TEST(SectionValues, MissingKeyNamesExpectedTypeAndSectionLine) {
  const Section root = Section::from_string("gain: 1\nbody:\n  other: 2\n", "robot.yaml", "ik_svc");
  const Section body = root.child("body");
  const ConfigError e = error_of([&] { body.require<double>("rate_hz"); });
  EXPECT_EQ(std::string(e.what()),
            "robot.yaml:2: key 'ik_svc.body.rate_hz' is missing (expected a float) in section "
            "starting at line 2");
  EXPECT_EQ(e.key(), "ik_svc.body.rate_hz");
  EXPECT_EQ(e.line(), 2);
  EXPECT_THAT(error_of([&] { body.require<double>("kp", Range::positive()); }).what(),
              HasSubstr("is missing (expected a float > 0)"));
}

TEST(SectionValues, DefaultAppliesOnlyWhenAbsent) {
  const Section s = ik_body("  rate_hz: 50\n");
  EXPECT_DOUBLE_EQ(s.get<double>("rate_hz", 100), 50.0);
  EXPECT_DOUBLE_EQ(s.get<double>("timeout_s", 0.5), 0.5);
  EXPECT_EQ(s.get<std::string>("frame", "base"), "base");
  EXPECT_EQ(s.get<std::vector<double>>("gains", {1, 2}), (std::vector<double>{1, 2}));
  EXPECT_NO_THROW(s.finish());
}

TEST(SectionValues, DefaultDoesNotHideWrongType) {
  const Section s = ik_body("  rate_hz: fast\n");
  EXPECT_THAT(
      error_of([&] { s.get<double>("rate_hz", 100); }).what(),
      HasSubstr("robot.yaml:2: key 'ik_svc.body.rate_hz': expected a float, found string 'fast'"));
}

TEST(SectionValues, RangeIsCheckedOnValuesAndElements) {
  const Section s = ik_body("  rate_hz: -5\n  ratio: 0.5\n  q_rad: [0.1, 4.0]\n");
  EXPECT_EQ(std::string(error_of([&] { s.require<double>("rate_hz", Range::positive()); }).what()),
            "robot.yaml:2: key 'ik_svc.body.rate_hz': expected a float > 0, found int '-5'");
  EXPECT_DOUBLE_EQ(s.require<double>("ratio", Range{0.0, 1.0}), 0.5);
  EXPECT_THAT(error_of([&] {
                s.require<std::vector<double>>("q_rad", Range{-3.14, 3.14});
              }).what(),
              HasSubstr("key 'ik_svc.body.q_rad[1]': expected a float in [-3.14, 3.14], found "
                        "float '4.0'"));
  EXPECT_EQ(s.get<int>("n", -1, Range::non_negative()), -1);
}

TEST(SectionValues, RangeDescriptions) {
  EXPECT_EQ(Range::positive().describe(), "> 0");
  EXPECT_EQ(Range::non_negative().describe(), ">= 0");
  EXPECT_EQ(Range::at_most(2.5).describe(), "<= 2.5");
  EXPECT_EQ((Range{0.0, 1.0, true, false}).describe(), "in (0, 1]");
  EXPECT_EQ(Range{}.describe(), "");
  EXPECT_FALSE(Range::positive().contains(0.0));
  EXPECT_TRUE(Range::between(0, 1).contains(1.0));
}

TEST(SectionValues, FixedSizeArray) {
  const Section s = ik_body("  p_WB_m: [0.1, 0.2, 0.3]\n  rpy_rad: [0, 1]\n");
  EXPECT_EQ((s.require<std::array<double, 3>>("p_WB_m")), (std::array<double, 3>{0.1, 0.2, 0.3}));
  const ConfigError e = error_of([&] { s.require<std::array<double, 3>>("rpy_rad"); });
  EXPECT_EQ(std::string(e.what()),
            "robot.yaml:3: key 'ik_svc.body.rpy_rad': expected a list of 3 floats, found a list "
            "of 2");
  EXPECT_EQ((s.get<std::array<double, 2>>("absent", {1, 2})), (std::array<double, 2>{1, 2}));
}

TEST(SectionValues, OneOfAcceptsAllowedAndDefault) {
  const Section s = ik_body("  layout: rows\n");
  EXPECT_EQ(s.one_of("layout", {"columns", "rows"}, "columns"), "rows");
  EXPECT_EQ(s.one_of("order", {"xyz", "zyx"}, "xyz"), "xyz");
  EXPECT_NO_THROW(s.finish());
}

TEST(SectionValues, OneOfRejectionListsAllowedValues) {
  const Section s = ik_body("  layout: colums\n  mode: 3\n");
  EXPECT_EQ(std::string(error_of([&] {
                          s.one_of("layout", {"columns", "rows"}, "rows");
                        }).what()),
            "robot.yaml:2: key 'ik_svc.body.layout': expected one of 'columns', 'rows', found "
            "string 'colums' (did you mean 'columns'?)");
  EXPECT_THAT(error_of([&] {
                s.require_one_of("mode", {"a", "b"});
              }).what(),
              HasSubstr("expected one of 'a', 'b', found int '3'"));
  EXPECT_THAT(error_of([&] {
                s.require_one_of("kind", {"a", "b"});
              }).what(),
              HasSubstr("key 'ik_svc.body.kind' is missing (expected one of 'a', 'b')"));
}

TEST(SectionValuesDeathTest, OneOfDefaultOutsideAllowedAborts) {
  const Section s = ik_body("  layout: rows\n");
  EXPECT_DEATH(s.one_of("layout", {"columns", "rows"}, "diagonal"), "not among the allowed");
}

TEST(SectionValues, FailNamesKeyAndLine) {
  const Section s = ik_body("  min_m: 2\n  max_m: 1\n");
  EXPECT_EQ(std::string(error_of([&] { s.fail("max_m", "must exceed min_m (2)"); }).what()),
            "robot.yaml:3: key 'ik_svc.body.max_m': must exceed min_m (2)");
}

}  // namespace
}  // namespace egomi::config
