// Structure: nested maps, lists of maps, optional children, keys(), has(), and the paths
// and lines in their errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "services/config/config.hpp"
#include "tests/unit/config/test_support.hpp"

namespace egomi::config {
namespace {

using ::testing::ElementsAre;
using testing::error_of;
using ::testing::HasSubstr;

constexpr const char* kArms =
    "arms:\n"
    "  - name: left\n"
    "    can_id: 1\n"
    "  - name: right\n"
    "    can_id: 2\n";

TEST(SectionStructure, ReadsNestedMaps) {
  const Section s =
      Section::from_string("body:\n  limits:\n    v_max_m_per_s: 1.5\n", "r.yaml", "ik_svc");
  const Section limits = s.child("body").child("limits");
  EXPECT_EQ(limits.path(), "ik_svc.body.limits");
  EXPECT_EQ(limits.line(), 2);
  EXPECT_DOUBLE_EQ(limits.require<double>("v_max_m_per_s"), 1.5);
  EXPECT_NO_THROW(s.finish());
}

TEST(SectionStructure, ReadsListOfMaps) {
  const Section s = Section::from_string(kArms, "r.yaml", "arm_driver");
  const std::vector<Section> arms = s.children("arms");
  ASSERT_EQ(arms.size(), 2u);
  EXPECT_EQ(arms[1].path(), "arm_driver.arms[1]");
  EXPECT_EQ(arms[1].line(), 4);
  EXPECT_EQ(arms[0].require<std::string>("name"), "left");
  EXPECT_EQ(arms[1].require<int>("can_id"), 2);
}

TEST(SectionStructure, ListElementErrorsNameIndexedPath) {
  const Section s = Section::from_string(kArms, "r.yaml", "arm_driver");
  const std::vector<Section> arms = s.children("arms");
  EXPECT_EQ(std::string(error_of([&] { arms[1].require<std::string>("can_id"); }).what()),
            "r.yaml:5: key 'arm_driver.arms[1].can_id': expected a string, found int '2' "
            "(quote it to make it a string)");
  EXPECT_THAT(error_of([&] { arms[0].require<double>("kp"); }).what(),
              HasSubstr("r.yaml:2: key 'arm_driver.arms[0].kp' is missing (expected a float) in "
                        "section starting at line 2"));
}

TEST(SectionStructure, ListElementMustBeMap) {
  const Section s = Section::from_string("arms:\n  - name: a\n  - 5\n", "r.yaml", "svc");
  EXPECT_EQ(std::string(error_of([&] { s.children("arms"); }).what()),
            "r.yaml:3: key 'svc.arms[1]': expected a map, found int '5'");
  EXPECT_THAT(error_of([&] { s.children("absent"); }).what(),
              HasSubstr("key 'svc.absent' is missing (expected a list of maps)"));
}

TEST(SectionStructure, ChildMustBeMap) {
  const Section s = Section::from_string("body: 3\nlist: [1]\n", "r.yaml", "svc");
  EXPECT_EQ(std::string(error_of([&] { s.child("body"); }).what()),
            "r.yaml:1: key 'svc.body': expected a map, found int '3'");
  EXPECT_THAT(error_of([&] { s.children("body"); }).what(),
              HasSubstr("key 'svc.body': expected a list of maps, found int '3'"));
  EXPECT_THAT(error_of([&] { s.child("missing"); }).what(),
              HasSubstr("key 'svc.missing' is missing (expected a map)"));
}

TEST(SectionStructure, OptionalChildrenAreEmptyWhenAbsent) {
  const Section s = Section::from_string("gain: 1\n", "r.yaml", "svc");
  const Section absent = s.optional_child("limits");
  EXPECT_DOUBLE_EQ(absent.get<double>("v_max_m_per_s", 2.0), 2.0);
  EXPECT_TRUE(s.optional_children("arms").empty());
  EXPECT_THAT(error_of([&] { absent.require<double>("v_max_m_per_s"); }).what(),
              HasSubstr("r.yaml: key 'svc.limits.v_max_m_per_s' is missing (expected a float); "
                        "section 'svc.limits' is absent"));
}

TEST(SectionStructure, EmptyValueReadsAsEmptyMapOrList) {
  const Section s = Section::from_string("limits:\narms:\n", "r.yaml", "svc");
  EXPECT_TRUE(s.child("limits").keys().empty());
  EXPECT_TRUE(s.children("arms").empty());
  EXPECT_NO_THROW(s.finish());
}

TEST(SectionStructure, KeysAndHas) {
  const Section s =
      Section::from_string("motors:\n  j2: {kp: 1}\n  j1: {kp: 2}\n", "r.yaml", "svc");
  const Section motors = s.child("motors");
  EXPECT_THAT(motors.keys(), ElementsAre("j2", "j1"));
  EXPECT_TRUE(motors.has("j1"));
  EXPECT_FALSE(motors.has("j3"));
  for (const std::string& name : motors.keys()) {
    motors.child(name).require<double>("kp");
  }
  EXPECT_NO_THROW(s.finish());
}

TEST(SectionStructure, CopiesShareTracking) {
  const Section s = Section::from_string("body:\n  rate_hz: 5\n", "r.yaml", "svc");
  const Section copy = s;
  s.child("body").require<double>("rate_hz");
  EXPECT_NO_THROW(copy.finish());
}

TEST(SectionStructure, DocumentMustBeMap) {
  EXPECT_EQ(
      std::string(error_of([] { Section::from_string("- 1\n- 2\n", "d.yaml", "svc"); }).what()),
      "d.yaml:1: section 'svc': expected a map, found a list");
  EXPECT_EQ(std::string(error_of([] { Section::from_string("just text", "d.yaml"); }).what()),
            "d.yaml:1: the top level: expected a map, found string 'just text'");
  EXPECT_NO_THROW(Section::from_string("", "d.yaml").finish());
}

}  // namespace
}  // namespace egomi::config
