// The simulated 2F-85 (pure, time passed in): activation timing, motion at the commanded
// speed, contact with an object, and the manual's fault rules.
#include <gtest/gtest.h>

#include "gripper_driver/gripper_model.hpp"

namespace egomi::gripper {
namespace {

GripperModel activated_model(GripperModelOptions o = {}) {
  o.activation_s = 0.5;
  GripperModel m(o);
  m.write_command(CommandRegisters::reset(), 0.0);
  m.write_command(CommandRegisters::activate(), 0.0);
  EXPECT_EQ(m.status(0.49).gSTA, ActivationStatus::kActivating);
  EXPECT_EQ(m.status(0.5).gSTA, ActivationStatus::kActivated);
  return m;
}

TEST(GripperModel, ActivationTakesItsTimeAndReportsTheManualsBytes) {
  GripperModel m = activated_model();
  EXPECT_EQ(m.status(0.6).to_registers()[0] >> 8, 0x31);
  EXPECT_EQ(m.status(0.6).gPO, 3);
}

TEST(GripperModel, FingersMoveAtTheCommandedSpeed) {
  GripperModel m = activated_model();
  m.write_command(CommandRegisters::go_to(228, 255, 100), 1.0);
  // 150 mm/s over 85 mm: the 225 ticks take 0.567 s.
  EXPECT_EQ(m.status(1.25).gOBJ, ObjectStatus::kMoving);
  EXPECT_NEAR(m.status(1.25).gPO, 3 + 225 * 0.25 / (85.0 / 150.0), 1.0);
  EXPECT_EQ(m.status(1.6).gOBJ, ObjectStatus::kAtPosition);
  EXPECT_EQ(m.status(1.6).gPO, 228);
  // At rSP 0 (20 mm/s) the way back takes 4.25 s.
  m.write_command(CommandRegisters::go_to(3, 0, 100), 2.0);
  EXPECT_NEAR(m.status(3.0).gPO, 228 - 225 / 4.25, 1.0);
}

TEST(GripperModel, ContactWithAnObjectStopsTheFingersThere) {
  GripperModelOptions o;
  o.object_raw = 120;
  GripperModel m = activated_model(o);
  m.write_command(CommandRegisters::go_to(228, 255, 200), 1.0);
  const StatusRegisters s = m.status(3.0);
  EXPECT_EQ(s.gOBJ, ObjectStatus::kContactClosing);
  EXPECT_EQ(s.gPO, 120);
  EXPECT_GT(s.gCU, 0);
  m.write_command(CommandRegisters::go_to(3, 255, 200), 3.0);
  EXPECT_EQ(m.status(4.0).gOBJ, ObjectStatus::kAtPosition);
  EXPECT_EQ(m.status(4.0).gPO, 3);
}

TEST(GripperModel, MajorFaultLatchesUntilActivationBitGoesZeroThenOne) {
  GripperModel m = activated_model();
  m.write_command(CommandRegisters::go_to(228, 10, 100), 1.0);
  m.inject_fault(kFaultOvercurrent, 1.1);
  const uint8_t stopped = m.status(1.1).gPO;
  EXPECT_EQ(m.status(2.0).gPO, stopped);
  EXPECT_EQ(m.status(2.0).gFLT, kFaultOvercurrent);
  m.write_command(CommandRegisters::go_to(3, 10, 100), 2.0);  // ignored
  EXPECT_EQ(m.status(2.5).gFLT, kFaultOvercurrent);
  m.write_command(CommandRegisters::reset(), 3.0);
  EXPECT_EQ(m.status(3.0).gFLT, 0);
  m.write_command(CommandRegisters::activate(), 3.0);
  EXPECT_EQ(m.status(3.6).gSTA, ActivationStatus::kActivated);
}

TEST(GripperModel, PriorityAndMinorFaults) {
  GripperModelOptions o;
  o.activation_s = 0.5;
  GripperModel m(o);
  m.write_command(CommandRegisters::go_to(100, 0, 0), 0.0);
  m.write_command([] { CommandRegisters c; c.rGTO = true; return c; }(), 0.1);
  EXPECT_EQ(m.status(0.1).gFLT, kFaultActivationBitNotSet);
  m.write_command(CommandRegisters::reset(), 0.2);
  m.write_command(CommandRegisters::activate(), 0.2);
  m.write_command(CommandRegisters::go_to(100, 0, 0), 0.3);
  EXPECT_EQ(m.status(0.3).gFLT, kFaultActionDelayed);
  EXPECT_EQ(m.status(0.8).gFLT, 0);
  m.inject_fault(kFaultOverTemperature, 1.0);
  EXPECT_EQ(m.status(1.0).gFLT, kFaultOverTemperature);
  m.clear_fault();
  m.on_request(1.0);
  m.on_request(2.5);
  EXPECT_EQ(m.status(2.5).gFLT, kFaultNoCommunication);
  m.write_command(CommandRegisters::go_to(100, 0, 0), 2.6);
  EXPECT_EQ(m.status(2.6).gFLT, 0);
}

}  // namespace
}  // namespace egomi::gripper
