// The common service main() as a user meets it: --help, bad configuration rejected with
// file, key and line, unknown keys and sections named, SIGTERM stops cleanly.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/support/dds_harness.hpp"
#include "tests/support/process.hpp"

namespace egomi::testing {
namespace {

class ServiceMainTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("egomi-svc-test-" + std::to_string(getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write_config(const std::string& text) {
    const auto path = dir_ / "robot.yaml";
    std::ofstream(path) << text;
    return path.string();
  }
  std::filesystem::path dir_;
};

TEST_F(ServiceMainTest, HelpListsCommonOptionsAndExitsZero) {
  Process p(project_binary("egomi_test_peer"), {"--help"});
  ASSERT_EQ(p.wait_exit(10.0), std::optional<int>(0));
  for (const char* option : {"--config", "--domain", "--log-level", "--section", "--check-config"}) {
    EXPECT_NE(p.stdout_text().find(option), std::string::npos) << option;
  }
}

TEST_F(ServiceMainTest, UnknownKeyInCommonIsRejectedWithFileLineAndSuggestion) {
  const auto cfg = write_config("common:\n  dds:\n    domian_id: 3\ntest_peer: {}\n");
  Process p(project_binary("egomi_test_peer"),
            {"--config", cfg, "--publish", "EStop", "--topic", "x", "--check-config"});
  ASSERT_EQ(p.wait_exit(10.0), std::optional<int>(2));
  const std::string err = p.stderr_text();
  EXPECT_NE(err.find("robot.yaml:3"), std::string::npos) << err;
  EXPECT_NE(err.find("common.dds.domian_id"), std::string::npos) << err;
  EXPECT_NE(err.find("domain_id"), std::string::npos) << err;
}

TEST_F(ServiceMainTest, WrongTypeIsRejectedNamingExpectedAndFound) {
  const auto cfg = write_config("common:\n  dds:\n    domain_id: three\ntest_peer: {}\n");
  Process p(project_binary("egomi_test_peer"),
            {"--config", cfg, "--publish", "EStop", "--topic", "x", "--check-config"});
  ASSERT_EQ(p.wait_exit(10.0), std::optional<int>(2));
  const std::string err = p.stderr_text();
  EXPECT_NE(err.find("common.dds.domain_id"), std::string::npos) << err;
  EXPECT_NE(err.find("three"), std::string::npos) << err;
}

TEST_F(ServiceMainTest, MissingOwnSectionIsAnError) {
  const auto cfg = write_config("common: {}\ntest_per: {}\n");
  Process p(project_binary("egomi_test_peer"),
            {"--config", cfg, "--publish", "EStop", "--topic", "x", "--check-config"});
  ASSERT_EQ(p.wait_exit(10.0), std::optional<int>(2));
  EXPECT_NE(p.stderr_text().find("test_peer"), std::string::npos) << p.stderr_text();
}

TEST_F(ServiceMainTest, ValidConfigPassesCheck) {
  const auto cfg = write_config("common:\n  dds:\n    domain_id: 3\ntest_peer: {}\n");
  Process p(project_binary("egomi_test_peer"),
            {"--config", cfg, "--publish", "EStop", "--topic", "x", "--check-config"});
  EXPECT_EQ(p.wait_exit(10.0), std::optional<int>(0)) << p.stderr_text();
}

TEST_F(ServiceMainTest, SigtermStopsCleanlyAndLeavesNoSharedMemory) {
  const ShmSnapshot shm;
  const DomainLease domain;
  {
    Process p(project_binary("egomi_test_peer"),
              {"--domain", domain.str(), "--publish", "EStop", "--topic", "x"});
    ASSERT_TRUE(p.wait_for_output("publishing", 15.0)) << p.stderr_text();
    EXPECT_EQ(p.terminate(10.0), std::optional<int>(0)) << p.stderr_text();
  }
  EXPECT_EQ(shm.added(), std::vector<std::string>{});
}

}  // namespace
}  // namespace egomi::testing
