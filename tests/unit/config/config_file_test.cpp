// ConfigFile: loading from disk (missing file, syntax errors), section lookup, the
// unknown-section check and the whole-file finish().
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "services/config/config.hpp"
#include "tests/unit/config/test_support.hpp"

namespace egomi::config {
namespace {

using ::testing::ElementsAre;
using testing::error_of;
using ::testing::HasSubstr;
using testing::TempDir;

constexpr const char* kRobot =
    "common:\n"
    "  robot: egomi_1\n"
    "ik_svc:\n"
    "  rate_hz: 200\n"
    "  body:\n"
    "    rat_hz: 5\n"
    "arm_driver:\n"
    "  bus: can0\n";

TEST(ConfigFile, LoadsFileAndReadsSections) {
  const TempDir dir;
  const auto path = dir.write("robot.yaml", kRobot);
  const ConfigFile file = ConfigFile::load(path);
  EXPECT_EQ(file.file(), path.string());
  EXPECT_THAT(file.section_names(), ElementsAre("common", "ik_svc", "arm_driver"));
  EXPECT_NO_THROW(file.check_sections({"common", "ik_svc", "arm_driver"}));
  EXPECT_EQ(file.section("common").require<std::string>("robot"), "egomi_1");
  const Section ik = file.section("ik_svc");
  EXPECT_EQ(ik.line(), 3);
  EXPECT_DOUBLE_EQ(ik.require<double>("rate_hz", Range::positive()), 200.0);
  ik.child("body").get<double>("rate_hz", 100);
  const ConfigError e = error_of([&] { file.finish(); });
  EXPECT_EQ(std::string(e.what()),
            path.string() + ":6: unknown key 'ik_svc.body.rat_hz' (did you mean 'rate_hz'?)");
  EXPECT_EQ(e.file(), path.string());
}

TEST(ConfigFile, FinishReportsAllOpenedSectionsOnly) {
  const ConfigFile file = ConfigFile::from_string(kRobot, "robot.yaml");
  file.section("common");
  file.section("ik_svc").require<int>("rate_hz");
  const ConfigError e = error_of([&] { file.finish(); });
  ASSERT_EQ(e.issues().size(), 2u);
  EXPECT_EQ(e.issues()[0].key, "common.robot");
  EXPECT_EQ(e.issues()[1].key, "ik_svc.body");
  EXPECT_THAT(e.what(), ::testing::Not(HasSubstr("arm_driver")));
}

TEST(ConfigFile, UnknownSectionWithSuggestion) {
  const ConfigFile file =
      ConfigFile::from_string("common: {}\nik_scv: {}\nfoo: {}\n", "robot.yaml");
  const ConfigError e = error_of([&] { file.check_sections({"common", "ik_svc"}); });
  EXPECT_EQ(std::string(e.what()),
            "robot.yaml:2: unknown section 'ik_scv' (did you mean 'ik_svc'?)\n"
            "robot.yaml:3: unknown section 'foo'");
  EXPECT_EQ(e.key(), "ik_scv");
}

TEST(ConfigFile, MissingSectionIsAnErrorUnlessOptional) {
  const ConfigFile file = ConfigFile::from_string("common: {}\nik_scv: {}\n", "robot.yaml");
  EXPECT_EQ(std::string(error_of([&] { file.section("ik_svc"); }).what()),
            "robot.yaml: section 'ik_svc' is missing (did you mean 'ik_scv'?)");
  const Section ik = file.optional_section("viz");
  EXPECT_DOUBLE_EQ(ik.get<double>("rate_hz", 30), 30.0);
  EXPECT_NO_THROW(ik.finish());
}

TEST(ConfigFile, SectionMustBeMap) {
  const ConfigFile file = ConfigFile::from_string("common: {}\nik_svc: 5\n", "robot.yaml");
  EXPECT_EQ(std::string(error_of([&] { file.section("ik_svc"); }).what()),
            "robot.yaml:2: key 'ik_svc': expected a map, found int '5'");
}

TEST(ConfigFile, TopLevelMustBeMap) {
  EXPECT_EQ(
      std::string(error_of([] { ConfigFile::from_string("- a\n- b\n", "robot.yaml"); }).what()),
      "robot.yaml:1: expected a map of sections at the top level, found a list");
  EXPECT_TRUE(ConfigFile::from_string("# nothing yet\n", "robot.yaml").section_names().empty());
}

TEST(ConfigFile, SyntaxErrorNamesFileLineAndColumn) {
  const TempDir dir;
  const auto path =
      dir.write("robot.yaml", "common:\n  robot: a\nik_svc:\n  gains: [1, 2\n  x: 1\n");
  const ConfigError e = error_of([&] { ConfigFile::load(path); });
  EXPECT_EQ(e.file(), path.string());
  EXPECT_EQ(e.line(), 5);
  EXPECT_THAT(e.what(), HasSubstr(path.string() + ":5: YAML syntax error at column"));
}

TEST(ConfigFile, MissingFileNamesPathAndErrno) {
  const TempDir dir;
  const auto path = dir.path() / "absent.yaml";
  const ConfigError e = error_of([&] { ConfigFile::load(path); });
  EXPECT_EQ(std::string(e.what()),
            path.string() + ": cannot open config file: No such file or directory (errno 2)");
  EXPECT_EQ(e.line(), 0);
}

TEST(ConfigFile, DirectoryIsNotReadable) {
  const TempDir dir;
  EXPECT_THAT(error_of([&] { ConfigFile::load(dir.path()); }).what(),
              HasSubstr(": cannot read config file: Is a directory"));
}

TEST(ConfigFile, DuplicateKeysAreRejected) {
  const ConfigError e = error_of([] {
    ConfigFile::from_string("ik_svc:\n  rate_hz: 1\n  gain: 2\n  rate_hz: 3\n", "robot.yaml");
  });
  EXPECT_EQ(std::string(e.what()),
            "robot.yaml:4: duplicate key 'ik_svc.rate_hz' (first at line 2)");
}

TEST(ConfigFile, SeveralDocumentsAreRejected) {
  EXPECT_EQ(std::string(error_of([] {
                          ConfigFile::from_string("a: 1\n---\nb: 2\n", "robot.yaml");
                        }).what()),
            "robot.yaml:3: holds 2 YAML documents; a config file holds exactly one");
}

}  // namespace
}  // namespace egomi::config
