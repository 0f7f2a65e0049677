// SimulatedMotor without a bus: PD tracking, damping, registers, control mode, the TIMEOUT
// register, fault codes and clearing them, temperatures, the initial position.
#include "services/dm/simulated_motor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/unit/dm/dm_test_frames.hpp"

namespace egomi::can::dm {
namespace {

using namespace egomi::can::dm::test;
using Bytes = std::vector<uint8_t>;

const MotorLimits kDM4310 = model_limits(MotorModel::kDM4310);

MotorConfig dm4310(uint16_t id = 1) {
  MotorConfig c;
  c.id = id;
  c.master_id = static_cast<uint16_t>(id + 0x10);
  c.model = MotorModel::kDM4310;
  return c;
}

Feedback fb(const std::optional<MotorReply>& r, const MotorLimits& l = kDM4310) {
  EXPECT_TRUE(r.has_value());
  return r ? decode_feedback(eight(r->data), l) : Feedback{};
}

Bytes bytes(const Payload& p) { return Bytes(p.begin(), p.end()); }

// Sends `c` every 1 ms from t0 for duration; returns the last feedback and the time after.
Feedback drive(SimulatedMotor& m, const MitCommand& c, int64_t& t, int64_t duration_ns) {
  Feedback last;
  for (const int64_t end = t + duration_ns; t < end; t += kMs) last = fb(m.handle(mit_frame(1, c, kDM4310), t));
  return last;
}

TEST(DmSimulatedMotor, AnswersEveryFrameAndStartsDisabled) {
  SimulatedMotor m(dm4310());
  const auto r = m.handle(mit_frame(1, MitCommand{1.0, 0, 10, 1, 0}, kDM4310), kMs);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->id, 0x11u);
  const Feedback f = fb(r);
  EXPECT_EQ(f.state, 0x0);
  EXPECT_EQ(f.id_nibble, 0x1);
  EXPECT_NEAR(f.torque_Nm, 0.0, 0.01);  // disabled: no torque, one LSB of 20/4095 around zero
  EXPECT_EQ(m.status().counters.mit_ignored_state, 1u);
  EXPECT_NEAR(f.temp_mosfet_C, 25.0, 0.5);
  // Not addressed: another id, the master id, an extended or FD frame.
  EXPECT_FALSE(m.handle(mit_frame(2, MitCommand{}, kDM4310), 2 * kMs).has_value());
  EXPECT_FALSE(m.handle(mit_frame(0x11, MitCommand{}, kDM4310), 2 * kMs).has_value());
  CanFrame ext = mit_frame(1, MitCommand{}, kDM4310);
  ext.extended = true;
  EXPECT_FALSE(m.handle(ext, 2 * kMs).has_value());
}

TEST(DmSimulatedMotor, PdTrackingConverges) {
  SimulatedMotor m(dm4310());
  int64_t t = 0;
  EXPECT_EQ(fb(m.handle(special_frame(1, Special::kEnable), t)).state, 0x1);
  const Feedback f = drive(m, MitCommand{1.0, 0.0, 10.0, 1.0, 0.0}, t, 2000 * kMs);
  EXPECT_EQ(f.state, 0x1);
  EXPECT_NEAR(f.position_rad, 1.0, 0.01);
  EXPECT_NEAR(f.velocity_rad_s, 0.0, 0.05);
  EXPECT_NEAR(m.status().position_rad, 1.0, 0.01);
  EXPECT_GT(m.status().counters.mit_applied, 1900u);
}

TEST(DmSimulatedMotor, TorqueIsClampedToTmax) {
  SimulatedMotor m(dm4310());
  int64_t t = 0;
  m.handle(special_frame(1, Special::kEnable), t);
  // kp 500 towards 10 rad: 5000 N·m asked, TMAX 10 given.
  const Feedback f = fb(m.handle(mit_frame(1, MitCommand{10.0, 0, 500, 0, 0}, kDM4310), t + kMs));
  EXPECT_NEAR(f.torque_Nm, 10.0, 0.01);
}

TEST(DmSimulatedMotor, DampingWhenKpIsZero) {
  SimulatedMotor m(dm4310());
  int64_t t = 0;
  m.handle(special_frame(1, Special::kEnable), t);
  const Feedback spinning = drive(m, MitCommand{0, 0, 0, 0, 1.0}, t, 200 * kMs);
  EXPECT_GT(spinning.velocity_rad_s, 3.0);
  const Feedback damped = drive(m, damping_command(2.0), t, 300 * kMs);
  EXPECT_LT(std::abs(damped.velocity_rad_s), 0.05);
  // Damping holds no position: the joint stopped where it got to.
  EXPECT_GT(damped.position_rad, 0.3);
}

TEST(DmSimulatedMotor, ADampedJointDoesNotCreepOnTheTorqueFieldsRoundingResidue) {
  // 0 N·m has no exact 12-bit code: the driver's damping frame carries a few hundredths of a
  // N·m. Dry friction holds the joint, as on a real arm; without it the joint crept into its
  // limits within seconds.
  SimulatedMotor m(dm4310());
  int64_t t = 0;
  m.handle(special_frame(1, Special::kEnable), t);
  MitCommand residue = damping_command(1.0);
  residue.torque_Nm = 0.02;
  const Feedback start = drive(m, residue, t, 100 * kMs);
  const Feedback later = drive(m, residue, t, 10'000 * kMs);
  EXPECT_NEAR(later.position_rad, start.position_rad, 1e-3);
  // A torque above the dry friction still moves it.
  residue.torque_Nm = 0.5;
  EXPECT_GT(drive(m, residue, t, 500 * kMs).position_rad, start.position_rad + 0.05);
}

TEST(DmSimulatedMotor, RegisterReadWriteEcho) {
  SimulatedMotor m(dm4310());
  // Read PMAX: echo of D0-D3 and 12.5f = 0x41480000.
  auto r = m.handle(register_frame({1, RegisterOp::kRead, 21, 0}), kMs);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->id, 0x11u);
  EXPECT_EQ(bytes(r->data), (Bytes{0x01, 0x00, 0x33, 0x15, 0x00, 0x00, 0x48, 0x41}));
  EXPECT_EQ(bits_float(*m.register_raw(22)), 30.0f);
  EXPECT_EQ(bits_float(*m.register_raw(23)), 10.0f);
  EXPECT_EQ(*m.register_raw(7), 0x11u);
  EXPECT_EQ(*m.register_raw(8), 0x01u);
  EXPECT_EQ(*m.register_raw(10), 1u);
  // Write TIMEOUT 2000: the reply echoes the request.
  r = m.handle(register_frame({1, RegisterOp::kWrite, 9, 2000}), 2 * kMs);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(bytes(r->data), (Bytes{0x01, 0x00, 0x55, 0x09, 0xD0, 0x07, 0x00, 0x00}));
  r = m.handle(register_frame({1, RegisterOp::kRead, 9, 0}), 3 * kMs);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(decode_register(r->data)->raw, 2000u);
  // VMAX 20: feedback and commands now scale over ±20 rad/s.
  m.handle(register_frame({1, RegisterOp::kWrite, 22, float_bits(20.0f)}), 4 * kMs);
  EXPECT_EQ(m.limits().vmax_rad_s, 20.0);
  r = m.handle(register_frame({1, RegisterOp::kRead, 22, 0}), 5 * kMs);
  EXPECT_EQ(bits_float(decode_register(r->data)->raw), 20.0f);
  // An invalid write keeps the old value, and the reply says so.
  r = m.handle(register_frame({1, RegisterOp::kWrite, 10, 7}), 6 * kMs);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(decode_register(r->data)->raw, 1u);
  EXPECT_EQ(m.status().counters.rejected_writes, 1u);
  // Unknown RID and a register frame for another motor: no reply.
  EXPECT_FALSE(m.handle(register_frame({1, RegisterOp::kRead, 42, 0}), 7 * kMs).has_value());
  EXPECT_EQ(m.status().counters.unknown_registers, 1u);
  EXPECT_FALSE(m.handle(register_frame({2, RegisterOp::kRead, 21, 0}), 7 * kMs).has_value());
}

TEST(DmSimulatedMotor, SaveEchoesAndRefreshAnswersWithFeedback) {
  SimulatedMotor m(dm4310(3));
  auto r = m.handle(register_frame({3, RegisterOp::kSave, 0, 0}), kMs);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(bytes(r->data), (Bytes{0x03, 0x00, 0xAA, 0x00, 0x00, 0x00, 0x00, 0x00}));
  r = m.handle(register_frame({3, RegisterOp::kRefresh, 0, 0}), 2 * kMs);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->id, 0x13u);
  EXPECT_EQ(r->data[0], 0x03);  // state disabled, id nibble 3
  // MST_ID takes effect at the save.
  m.handle(register_frame({3, RegisterOp::kWrite, 7, 0x23}), 3 * kMs);
  EXPECT_EQ(m.master_id(), 0x13);
  m.handle(register_frame({3, RegisterOp::kSave, 0, 0}), 4 * kMs);
  EXPECT_EQ(m.master_id(), 0x23);
}

TEST(DmSimulatedMotor, CtrlModeOtherThanMitIgnoresMitFrames) {
  MotorConfig c = dm4310();
  c.ctrl_mode = ControlMode::kPositionVelocity;
  SimulatedMotor m(c);
  int64_t t = 0;
  EXPECT_EQ(fb(m.handle(special_frame(1, Special::kEnable), t)).state, 0x1);
  const Feedback f = drive(m, MitCommand{1.0, 0, 10, 1, 0}, t, 500 * kMs);
  EXPECT_EQ(f.state, 0x1);  // answered, enabled...
  EXPECT_NEAR(f.position_rad, 0.0, 0.001);  // ...but nothing moved
  EXPECT_EQ(m.status().counters.mit_ignored_mode, 500u);
  EXPECT_EQ(m.status().counters.mit_applied, 0u);
  // Frames on id + 0x100 are this mode's: answered, counted.
  EXPECT_TRUE(m.handle(mit_frame(0x101, MitCommand{}, kDM4310), t).has_value());
  EXPECT_EQ(m.status().counters.other_mode_frames, 1u);
  // Back to MIT: applied.
  m.handle(register_frame({1, RegisterOp::kWrite, 10, 1}), t);
  const Feedback g = drive(m, MitCommand{1.0, 0, 10, 1, 0}, t, 2000 * kMs);
  EXPECT_NEAR(g.position_rad, 1.0, 0.01);
}

TEST(DmSimulatedMotor, TimeoutRegisterDampsAfterSilence) {
  MotorConfig c = dm4310();
  c.timeout_register = 200;  // 200 x 50 µs = 10 ms
  SimulatedMotor m(c);
  m.handle(special_frame(1, Special::kEnable), 0);
  m.handle(mit_frame(1, MitCommand{0, 0, 0, 0, 2.0}, kDM4310), 5 * kMs);
  m.advance(14 * kMs);
  EXPECT_EQ(m.state(), 0x1);
  m.advance(15 * kMs);  // exactly 10 ms after the last command
  EXPECT_EQ(m.state(), 0xD);
  EXPECT_TRUE(m.status().damping);
  EXPECT_EQ(m.status().counters.timeouts, 1u);
  // Latched: commands are answered with 0xD and not applied; the motor slows down.
  const double v0 = m.status().velocity_rad_s;
  EXPECT_GT(v0, 0.1);
  const Feedback f = fb(m.handle(mit_frame(1, MitCommand{0, 0, 0, 0, 2.0}, kDM4310), 100 * kMs));
  EXPECT_EQ(f.state, 0xD);
  EXPECT_LT(std::abs(f.velocity_rad_s), v0);
  EXPECT_LT(f.torque_Nm, 0.01);  // damping opposes the motion
  // Clear error: disabled; enable again: enabled, limp until the first command.
  EXPECT_EQ(fb(m.handle(special_frame(1, Special::kClearError), 101 * kMs)).state, 0x0);
  EXPECT_EQ(fb(m.handle(special_frame(1, Special::kEnable), 102 * kMs)).state, 0x1);
  EXPECT_EQ(m.status().command.kp_Nm_per_rad, 0.0);
}

TEST(DmSimulatedMotor, TimeoutZeroIsOff) {
  SimulatedMotor m(dm4310());
  m.handle(special_frame(1, Special::kEnable), 0);
  m.advance(1000 * kMs);
  EXPECT_EQ(m.state(), 0x1);
}

TEST(DmSimulatedMotor, TimeoutOnlyWhileEnabled) {
  MotorConfig c = dm4310();
  c.timeout_register = 20;  // 1 ms
  SimulatedMotor m(c);
  m.advance(100 * kMs);
  EXPECT_EQ(m.state(), 0x0);
}

TEST(DmSimulatedMotor, InjectedFaultsAreLatchedUntilCleared) {
  SimulatedMotor m(dm4310(5));
  m.handle(special_frame(5, Special::kEnable), 0);
  m.inject_fault(static_cast<uint8_t>(MotorState::kOverCurrent), kMs);
  auto r = m.handle(mit_frame(5, MitCommand{1, 0, 10, 1, 0}, kDM4310), 2 * kMs);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->data[0], 0xA5);  // overcurrent, id 5
  EXPECT_NEAR(decode_feedback(eight(r->data), kDM4310).torque_Nm, 0.0, 0.01);
  // Enable and disable do not leave a fault.
  EXPECT_EQ(fb(m.handle(special_frame(5, Special::kEnable), 3 * kMs)).state, 0xA);
  EXPECT_EQ(fb(m.handle(special_frame(5, Special::kDisable), 4 * kMs)).state, 0xA);
  EXPECT_EQ(fb(m.handle(special_frame(5, Special::kClearError), 5 * kMs)).state, 0x0);
  EXPECT_EQ(fb(m.handle(special_frame(5, Special::kEnable), 6 * kMs)).state, 0x1);
  // Lost communication damps.
  m.inject_fault(static_cast<uint8_t>(MotorState::kLostCommunication), 7 * kMs);
  EXPECT_EQ(fb(m.handle(mit_frame(5, MitCommand{}, kDM4310), 8 * kMs)).state, 0xD);
  EXPECT_TRUE(m.status().damping);
  m.clear_error(9 * kMs);
  EXPECT_EQ(m.state(), 0x0);
}

TEST(DmSimulatedMotor, StartsAtItsInitialPositionInItsFirstFeedbackFrame) {
  // The YAM neck's nominal posture (sim.yaml's motor_sim_neck), one motor per value.
  const double q_nom[] = {0.0, 2.2, 0.9, -0.271, 0.0, 0.0};
  for (uint16_t id = 1; id <= 6; ++id) {
    SCOPED_TRACE(id);
    MotorConfig c = dm4310(id);
    c.initial_position_rad = q_nom[id - 1];
    SimulatedMotor m(c);
    // The first frame it sees is the driver's enable; its reply is the first feedback.
    const auto reply = m.handle(special_frame(id, Special::kEnable), kMs);
    ASSERT_TRUE(reply.has_value());
    const Feedback f = decode_feedback(eight(reply->data), kDM4310);
    EXPECT_EQ(f.id_nibble, id);
    EXPECT_NEAR(f.position_rad, q_nom[id - 1], 2 * kDM4310.pmax_rad / 65535.0);  // one step of the field
    EXPECT_NEAR(f.velocity_rad_s, 0.0, 2 * kDM4310.vmax_rad_s / 4095.0);
    EXPECT_DOUBLE_EQ(m.status().position_rad, q_nom[id - 1]);
  }
}

TEST(DmSimulatedMotor, SetZeroAndMalformedFrames) {
  MotorConfig c = dm4310();
  c.initial_position_rad = 0.7;
  SimulatedMotor m(c);
  EXPECT_NEAR(fb(m.handle(mit_frame(1, MitCommand{}, kDM4310), kMs)).position_rad, 0.7, 0.001);
  EXPECT_NEAR(fb(m.handle(special_frame(1, Special::kSetZero), 2 * kMs)).position_rad, 0.0, 0.001);
  const uint8_t short_bytes[3] = {1, 2, 3};
  EXPECT_FALSE(m.handle(frame_of(1, short_bytes), 3 * kMs).has_value());
  EXPECT_EQ(m.status().counters.malformed, 1u);
}

TEST(DmSimulatedMotor, TemperatureRisesSlowlyWithTorque) {
  SimulatedMotor m(dm4310());
  m.handle(special_frame(1, Special::kEnable), 0);
  // ±8 N·m feed-forward, switching every 10 ms: |τ| = 8 N·m on average, the joint shakes in
  // place. Steady-state rises 8 °C (MOSFET, τ 30 s) and 16 °C (rotor, τ 120 s).
  int64_t t = 0;
  for (int i = 0; i < 3000; ++i) {
    t += 10 * kMs;
    const double tau = (i % 2 == 0) ? 8.0 : -8.0;
    m.handle(mit_frame(1, MitCommand{0.0, 0.0, 0.0, 0.0, tau}, kDM4310), t);
    if (i == 0) {
      EXPECT_LT(m.status().temp_rotor_C, 25.5);  // slowly
    }
  }
  // After 30 s: 8 (1 - e^-1) = 5.1 °C and 16 (1 - e^-0.25) = 3.5 °C.
  EXPECT_NEAR(m.status().temp_mosfet_C, 25.0 + 5.1, 0.5);
  EXPECT_NEAR(m.status().temp_rotor_C, 25.0 + 3.5, 0.5);
}

}  // namespace
}  // namespace egomi::can::dm
