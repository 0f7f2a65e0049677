// read_chain_config: the shipped driver configs load, and each kind of mistake in a chain is
// rejected at start-up with the key named.
#include "services/motors/chain_config.hpp"

#include <gtest/gtest.h>

#include "services/config/config_file.hpp"

namespace egomi::motors {
namespace {

const char* kChain = R"(
bus: "udp:239.74.163.99:43113"
rate_hz: 250
joints:
  - {name: a, id: 1, model: DM4340, min_rad: -1, max_rad: 1, kp_Nm_per_rad: 80, kd_Nm_s_per_rad: 5}
  - {name: b, id: 2, model: DM4310, min_rad: 0, max_rad: 2, kp_Nm_per_rad: 10, kd_Nm_s_per_rad: 1.5,
     direction: -1, offset_rad: 0.5, master_id: 40}
)";

ChainConfig read(const std::string& yaml) {
  const auto s = config::Section::from_string(yaml, "test.yaml", "chain");
  ChainConfig c = read_chain_config(s, "neck");
  s.finish();
  return c;
}

std::string error_of(const std::string& yaml) {
  try {
    read(yaml);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ChainConfig, ReadsJointsWithDefaultsAndOverrides) {
  const ChainConfig c = read(kChain);
  ASSERT_EQ(c.motors.size(), 2u);
  EXPECT_EQ(c.group, "neck");
  EXPECT_EQ(c.bus_url, "udp:239.74.163.99:43113");
  EXPECT_EQ(c.motors[0].master_id, 0x11u);  // id + 0x10 by default
  EXPECT_EQ(c.motors[1].master_id, 40u);
  EXPECT_EQ(c.motors[1].model, can::dm::MotorModel::kDM4310);
  EXPECT_EQ(c.motors[1].direction, -1.0);
  EXPECT_DOUBLE_EQ(c.motors[1].offset_rad, 0.5);
  EXPECT_DOUBLE_EQ(c.motors[0].damping_kd_Nm_s_per_rad, 5.0);  // defaults to kd
  EXPECT_DOUBLE_EQ(c.command_timeout_s, 0.1);
}

TEST(ChainConfig, RejectsEachMistakeNamingTheKey) {
  std::string y = kChain;
  EXPECT_NE(error_of(std::string(kChain).replace(y.find("DM4340"), 6, "DM9999")).find("model"), std::string::npos);
  EXPECT_NE(error_of(std::string(kChain).replace(y.find("id: 2"), 5, "id: 1")).find("twice"), std::string::npos);
  EXPECT_NE(error_of(std::string(kChain).replace(y.find("max_rad: 1"), 10, "max_rad: -2")).find("max_rad"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kChain).replace(y.find("kp_Nm_per_rad: 80"), 17, "kp_Nm_per_rad: 900"))
                .find("kp_Nm_per_rad"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kChain) + "reply_timeout_s: 0.005\n").find("reply_timeout_s"), std::string::npos);
  EXPECT_NE(error_of(std::string(kChain) + "motor_lost_s: 0.001\n").find("motor_lost_s"), std::string::npos);
  EXPECT_NE(error_of(std::string(kChain) + "rate_hzz: 3\n").find("rate_hzz"), std::string::npos);
  EXPECT_NE(error_of(std::string(kChain).replace(y.find("direction: -1"), 13, "direction: 2")).find("direction"),
            std::string::npos);
}

TEST(ChainConfig, TheShippedDriverConfigsLoad) {
  for (const auto& [file, section, groups] :
       std::vector<std::tuple<std::string, std::string, std::vector<std::string>>>{
           {"neck_driver.yaml", "neck_driver", {"neck"}},
           {"arm_driver.yaml", "arm_driver", {"torso", "arm_left", "arm_right"}}}) {
    SCOPED_TRACE(file);
    const auto cfg = config::ConfigFile::load(std::string(EGOMI_SOURCE_DIR) + "/deploy/config/" + file);
    const auto chains = cfg.section(section).child("chains");
    for (const auto& g : groups) {
      const ChainConfig c = read_chain_config(chains.child(g), g);
      EXPECT_GE(c.motors.size(), 6u);
      EXPECT_LE(c.motors.size(), kMaxMotorsPerChain);
    }
  }
}

}  // namespace
}  // namespace egomi::motors
