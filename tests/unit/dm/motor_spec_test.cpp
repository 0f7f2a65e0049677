// Motor lists of the simulator: the --motors syntax and the robot presets.
#include "services/dm/motor_spec.hpp"

#include <gtest/gtest.h>

namespace egomi::can::dm {
namespace {

TEST(DmMotorSpec, ParsesIdsModelsAndMasterIds) {
  MotorConfig defaults;
  defaults.timeout_register = 2000;
  const auto list = parse_motor_list("1:DM4340, 0x04:dm4310 ,7:DM4310:0x27", defaults);
  ASSERT_EQ(list.size(), 3u);
  EXPECT_EQ(list[0].id, 1);
  EXPECT_EQ(list[0].master_id, 0x11);
  EXPECT_EQ(list[0].model, MotorModel::kDM4340);
  EXPECT_EQ(list[0].timeout_register, 2000u);
  EXPECT_EQ(list[1].id, 4);
  EXPECT_EQ(list[1].master_id, 0x14);
  EXPECT_EQ(list[1].model, MotorModel::kDM4310);
  EXPECT_EQ(list[2].master_id, 0x27);
  EXPECT_EQ(describe_motor_list(list),
            "0x01 DM4340 (master 0x11), 0x04 DM4310 (master 0x14), 0x07 DM4310 (master 0x27)");
}

TEST(DmMotorSpec, RejectsMalformedLists) {
  for (const char* bad : {"", "1", "1:DM9999", "0:DM4310", "0x800:DM4310", "x:DM4310", "1:DM4310,1:DM4340",
                          "1:DM4310,", "1:DM4310:2:3"}) {
    EXPECT_THROW(parse_motor_list(bad), MotorSpecError) << bad;
  }
}

TEST(DmMotorSpec, Presets) {
  const auto yam = preset_motor_list("yam");
  ASSERT_EQ(yam.size(), 6u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(yam[static_cast<std::size_t>(i)].model, MotorModel::kDM4340);
  for (int i = 3; i < 6; ++i) EXPECT_EQ(yam[static_cast<std::size_t>(i)].model, MotorModel::kDM4310);
  const auto yam_gripper = preset_motor_list("yam_gripper");
  ASSERT_EQ(yam_gripper.size(), 7u);
  EXPECT_EQ(yam_gripper[6].id, 7);
  EXPECT_EQ(yam_gripper[6].model, MotorModel::kDM4310);
  const auto openarm = preset_motor_list("openarm");
  ASSERT_EQ(openarm.size(), 8u);
  EXPECT_EQ(openarm[0].model, MotorModel::kDM8009);
  EXPECT_EQ(openarm[1].model, MotorModel::kDM8009);
  EXPECT_EQ(openarm[2].model, MotorModel::kDM4340);
  EXPECT_EQ(openarm[3].model, MotorModel::kDM4340);
  for (std::size_t i = 4; i < 8; ++i) EXPECT_EQ(openarm[i].model, MotorModel::kDM4310);
  EXPECT_EQ(openarm[7].id, 8);
  EXPECT_EQ(openarm[7].master_id, 0x18);
  EXPECT_THROW(preset_motor_list("rby1"), MotorSpecError);
}

}  // namespace
}  // namespace egomi::can::dm
