// One nominal posture: the scene's q_nominal_rad (the solvers' rest) is where every shipped
// driver configuration homes each joint, matched by joint name.
#include <gtest/gtest.h>

#include <string>

#include "ik_svc/robot_scene.hpp"
#include "services/config/config_file.hpp"
#include "services/motors/chain_config.hpp"

namespace egomi::ik {
namespace {

struct Shipped {
  const char* file;
  const char* driver;
  const char* chain;
};

TEST(NominalPostureTest, EveryShippedDriverHomesEveryJointToTheScenesNominalPosture) {
  const RobotScene scene = RobotScene::load(RobotScene::default_scene_path());
  const auto nominal_of = [&](const std::string& group, std::size_t i) {
    if (group == "neck") return scene.neck_nominal()[static_cast<Eigen::Index>(i)];
    const int offset = group == "torso" ? 0 : group == "arm_left" ? kLeftArmOffset : kRightArmOffset;
    return scene.body_nominal()[offset + static_cast<Eigen::Index>(i)];
  };
  int checked = 0;
  for (const Shipped& s : {Shipped{"neck_driver.yaml", "neck_driver", "neck"}, Shipped{"sim.yaml", "neck_driver", "neck"},
                           Shipped{"arm_driver.yaml", "arm_driver", "torso"}, Shipped{"arm_driver.yaml", "arm_driver", "arm_left"},
                           Shipped{"arm_driver.yaml", "arm_driver", "arm_right"}, Shipped{"sim.yaml", "arm_driver", "torso"},
                           Shipped{"sim.yaml", "arm_driver", "arm_left"}, Shipped{"sim.yaml", "arm_driver", "arm_right"}}) {
    SCOPED_TRACE(std::string(s.file) + " " + s.driver + "." + s.chain);
    const auto file = config::ConfigFile::load(std::string(EGOMI_SOURCE_DIR) + "/deploy/config/" + s.file);
    const motors::ChainConfig chain = motors::read_chain_config(file.section(s.driver).child("chains").child(s.chain), s.chain);
    const std::vector<std::string>& names = scene.joint_names(s.chain);
    ASSERT_EQ(chain.motors.size(), names.size());
    for (std::size_t i = 0; i < names.size(); ++i) {
      ASSERT_EQ(chain.motors[i].joint, names[i]);
      ASSERT_TRUE(chain.motors[i].home_rad.has_value()) << names[i];
      EXPECT_NEAR(*chain.motors[i].home_rad, nominal_of(s.chain, i), 1e-4) << names[i];
      ++checked;
    }
  }
  EXPECT_EQ(checked, 2 * (6 + 6 + 7 + 7));
}

}  // namespace
}  // namespace egomi::ik
