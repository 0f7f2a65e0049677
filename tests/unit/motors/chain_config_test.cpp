// read_chain_config: the shipped driver configs load (with their homes, which the simulators of
// sim.yaml start at), and each kind of mistake in a chain is rejected at start-up with the key
// named.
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
  EXPECT_FALSE(c.has_home());
  EXPECT_FALSE(c.motors[0].home_rad.has_value());
  EXPECT_DOUBLE_EQ(c.homing_velocity_rad_s, 0.3);
  EXPECT_DOUBLE_EQ(c.home_tolerance_rad, 0.02);
}

// kChain with a home on joint a and on joint b (empty: none).
std::string with_homes(const std::string& home_a, const std::string& home_b,
                       const std::string& extra = "") {
  std::string y = kChain;
  if (!home_a.empty()) {
    y.replace(y.find("kd_Nm_s_per_rad: 5}"), 19, "kd_Nm_s_per_rad: 5, home_rad: " + home_a + "}");
  }
  if (!home_b.empty()) {
    y.replace(y.find("master_id: 40}"), 14, "master_id: 40, home_rad: " + home_b + "}");
  }
  return y + extra;
}

TEST(ChainConfig, ReadsHomesAndTheHomingKeys) {
  const ChainConfig c = read(with_homes("0.5", "0", "homing_velocity_rad_s: 0.5\nhome_tolerance_rad: 0.01\n"));
  EXPECT_TRUE(c.has_home());
  EXPECT_DOUBLE_EQ(*c.motors[0].home_rad, 0.5);
  EXPECT_DOUBLE_EQ(*c.motors[1].home_rad, 0.0);  // on its lower limit: inside
  EXPECT_DOUBLE_EQ(c.homing_velocity_rad_s, 0.5);
  EXPECT_DOUBLE_EQ(c.home_tolerance_rad, 0.01);
}

TEST(ChainConfig, HomesAreOnEveryJointOrNoneAndInsideTheLimits) {
  // All or none, whichever joint lacks it.
  std::string e = error_of(with_homes("0.5", ""));
  EXPECT_NE(e.find("joints[1].home_rad"), std::string::npos) << e;
  EXPECT_NE(e.find("every joint of a chain or on none"), std::string::npos) << e;
  EXPECT_NE(e.find("'b' has none"), std::string::npos) << e;
  e = error_of(with_homes("", "1"));
  EXPECT_NE(e.find("joints[0].home_rad"), std::string::npos) << e;
  EXPECT_NE(e.find("'a' has none"), std::string::npos) << e;
  // Outside [min_rad, max_rad] (b: [0, 2]).
  e = error_of(with_homes("0.5", "-0.01"));
  EXPECT_NE(e.find("joints[1].home_rad"), std::string::npos) << e;
  EXPECT_NE(e.find("inside the joint's limits"), std::string::npos) << e;
  e = error_of(with_homes("1.5", "1"));
  EXPECT_NE(e.find("joints[0].home_rad"), std::string::npos) << e;
  // The chain keys.
  e = error_of(with_homes("0.5", "1", "homing_velocity_rad_s: 0\n"));
  EXPECT_NE(e.find("homing_velocity_rad_s"), std::string::npos) << e;
  e = error_of(with_homes("0.5", "1", "home_tolerance_rad: -0.1\n"));
  EXPECT_NE(e.find("home_tolerance_rad"), std::string::npos) << e;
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
      EXPECT_TRUE(c.has_home()) << g;
    }
  }
}

// In sim.yaml every simulated motor starts at its joint's home (in the motor's frame), and the
// drivers' sections there home where the drivers' own files do, so homing in the simulated
// stack is immediate.
TEST(ChainConfig, SimulatorsStartAtTheDriversHomes) {
  const auto shipped = [](const std::string& file, const std::string& driver, const std::string& group) {
    const auto cfg = config::ConfigFile::load(std::string(EGOMI_SOURCE_DIR) + "/deploy/config/" + file);
    return read_chain_config(cfg.section(driver).child("chains").child(group), group);
  };
  // The homes are the scene's nominal posture: tests/unit/ik_svc/nominal_posture_test.cpp.
  const auto sim = config::ConfigFile::load(std::string(EGOMI_SOURCE_DIR) + "/deploy/config/sim.yaml");
  for (const auto& [driver, group] : std::vector<std::pair<std::string, std::string>>{
           {"neck_driver", "neck"},
           {"arm_driver", "torso"},
           {"arm_driver", "arm_left"},
           {"arm_driver", "arm_right"}}) {
    SCOPED_TRACE(group);
    const ChainConfig c = read_chain_config(sim.section(driver).child("chains").child(group), group);
    const ChainConfig standalone = shipped(driver + ".yaml", driver, group);
    const auto initial =
        sim.section("motor_sim_" + group).require<std::vector<double>>("initial_position_rad");
    ASSERT_EQ(initial.size(), c.motors.size());
    for (std::size_t i = 0; i < c.motors.size(); ++i) {
      const auto& m = c.motors[i];
      ASSERT_TRUE(m.home_rad.has_value()) << m.joint;
      EXPECT_DOUBLE_EQ(*m.home_rad, *standalone.motors[i].home_rad)
          << m.joint << ": sim.yaml and " << driver << ".yaml";
      EXPECT_NEAR(m.direction * initial[i] + m.offset_rad, *m.home_rad, 1e-9) << m.joint;
    }
  }
}

}  // namespace
}  // namespace egomi::motors
