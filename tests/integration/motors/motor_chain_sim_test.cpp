// The motor chain against the simulated DM motors over the userspace CAN bus: start-up
// (registers read and set, enable only when every motor answered), tracking, damping in the
// cycle after the command timeout, fail-fast on an injected motor error with an explicit
// reset, lost replies counted, garbage and wrong-id frames ignored, e-stop, the limit check,
// and stop = damp then disable. How fast the chain reacts is counted in its control cycles,
// from the frames it put on the bus (the chain's own send stamps), never in wall-clock time:
// a loaded machine stretches the cycles but must not add to them. Wall-clock waits are loose
// sanity bounds (about a second, 250 cycles).
#include "tests/integration/motors/chain_fixture.hpp"

namespace egomi::motors::testing {
namespace {

using egomi::testing::wait_until;

constexpr std::array<double, 6> kHome = {0.0, 0.2, 0.2, 0.0, 0.0, 0.0};
constexpr std::array<double, 6> kPose = {0.4, 0.8, 0.6, -0.3, 0.5, -0.4};

std::vector<dm::MotorConfig> yam_motors() { return dm::preset_motor_list("yam"); }

TEST_F(ChainOnSim, StartUpReadsRegistersSetsMitAndTheMotorTimeoutThenEnables) {
  auto motors = yam_motors();
  motors[2].ctrl_mode = dm::ControlMode::kVelocity;  // left in another mode by someone
  start(motors, yam_chain(unique_bus_url()));
  ASSERT_TRUE(lifecycle_is(ChainLifecycle::kActive, 5.0)) << chain_->snapshot().message;
  const auto snap = chain_->snapshot();
  for (const auto& s : sim_->status()) {
    SCOPED_TRACE(s.id);
    EXPECT_EQ(s.ctrl_mode, dm::ControlMode::kMit);
    EXPECT_EQ(s.timeout_register, 10000u);  // motor_timeout_s 0.5 s in units of 50 µs
    EXPECT_EQ(s.state, static_cast<uint8_t>(dm::MotorState::kEnabled));
    EXPECT_DOUBLE_EQ(snap.motors[s.id - 1u].limits.vmax_rad_s, s.limits.vmax_rad_s);
  }
  // Damping until the first command.
  ASSERT_TRUE(wait_until([&] { return sim_all_damped(); }, 1.0));
}

TEST_F(ChainOnSim, ScalesWithTheRegistersNotTheModelTable) {
  auto motors = yam_motors();
  start(motors, yam_chain(unique_bus_url()), false);
  // Reconfigured motor: VMAX 20 instead of the DM4310's 30 (the "0.8 scale" bug of a wrong table).
  sim_->with_bank([](dm::MotorBank& bank, int64_t) {
    bank.motor(4)->handle(can::make_frame(dm::kRegisterId,
                                          dm::encode_register({4, dm::RegisterOp::kWrite, 22, dm::float_bits(20.0F)})),
                          0);
  });
  chain_->start();
  ASSERT_TRUE(lifecycle_is(ChainLifecycle::kActive, 5.0)) << chain_->snapshot().message;
  EXPECT_DOUBLE_EQ(chain_->snapshot().motors[3].limits.vmax_rad_s, 20.0);
}

TEST_F(ChainOnSim, EnablesOnlyAfterEveryMotorHasAnswered) {
  auto motors = yam_motors();
  motors.pop_back();  // neck_5 (0x06) does not answer
  start(motors, yam_chain(unique_bus_url()));
  ASSERT_TRUE(wait_until([&] { return chain_->snapshot().message.find("neck_5") != std::string::npos; }, 5.0))
      << chain_->snapshot().message;
  // Keep checking for a while: never enabled, never active.
  const int64_t end = monotonic_ns() + s_to_ns(0.7);
  while (monotonic_ns() < end) {
    ASSERT_EQ(chain_->snapshot().lifecycle, ChainLifecycle::kConfigured);
    for (const auto& s : sim_->status()) ASSERT_EQ(s.state, static_cast<uint8_t>(dm::MotorState::kDisabled));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

TEST_F(ChainOnSim, TracksTargetsAndReportsTheMeasuredPositions) {
  start(yam_motors(), yam_chain(unique_bus_url()));
  ASSERT_TRUE(lifecycle_is(ChainLifecycle::kActive, 5.0)) << chain_->snapshot().message;
  const uint64_t cycles0 = cycles();
  std::thread commander([&] { stream(kPose, 2.0); });
  const bool reached = wait_until([&] { return sim_at(kPose, 0.02); }, 2.0);
  commander.join();
  ASSERT_TRUE(reached);
  const auto snap = chain_->snapshot();
  const auto st = sim_->status();
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(snap.motors[i].position_rad, st[i].position_rad, 0.01) << i;
    EXPECT_LE(std::abs(snap.motors[i].velocity_rad_s), 0.5) << i;
  }
  EXPECT_FALSE(snap.damping);
  // A reply later than reply_timeout_s (3 ms of wall-clock time) counts as lost: how many are
  // is the host's scheduling latency, not the chain's behaviour (a third of them under two
  // busy loops on 2 cores), so it is printed here and measured by the `can` benchmark
  // (lost_replies_per_1000_cycles), not asserted. The readings above show that the replies
  // are read.
  std::printf("%llu of %llu replies late\n", static_cast<unsigned long long>(count("lost_reply")),
              static_cast<unsigned long long>(6 * (cycles() - cycles0)));
}

TEST_F(ChainOnSim, DampsInTheCycleAfterTheCommandTimeout) {
  const ChainConfig config = yam_chain(unique_bus_url());
  start(yam_motors(), config);
  ASSERT_TRUE(lifecycle_is(ChainLifecycle::kActive, 5.0)) << chain_->snapshot().message;
  stream(kHome, 0.5);
  // Compared on the chain's own send stamps (CLOCK_REALTIME in each datagram), so the
  // sniffer's scheduling does not count. The chain stamps the last command between these two.
  // (A commander stalled for longer than the timeout by a loaded machine may have timed out
  // already while streaming: only the timeout after the last command is counted.)
  const uint64_t timeouts_before = count("command_timeout");
  const int64_t before_command_ns = realtime_ns();
  chain_->set_targets(targets(kHome));
  const int64_t after_command_ns = realtime_ns();
  int64_t damped_ns = 0;
  ASSERT_TRUE(wait_until([&] { return (damped_ns = all_damped_after(before_command_ns)) != 0; }, 1.0 + config.command_timeout_s))
      << "not damped within 1 s of the command timeout";
  const double after_timeout_s = ns_to_s(damped_ns - before_command_ns) - config.command_timeout_s;
  EXPECT_GE(after_timeout_s, -0.001) << "damped before the timeout";
  // Each cycle compares its start with the last command's stamp: only a cycle that started
  // before the timeout ran out, and sent its frames after, may still be position control.
  const int64_t timeout_ns = after_command_ns + s_to_ns(config.command_timeout_s);
  const std::size_t cycles = cycles_controlled_between(timeout_ns, damped_ns);
  std::printf("damped %.2f ms after the command timeout, %zu position-control cycles after it\n", after_timeout_s * 1e3,
              cycles);
  EXPECT_LE(cycles, 1u) << "position control went on after the command timeout";
  EXPECT_TRUE(wait_until([&] { return sim_all_damped(); }, 1.0));
  EXPECT_EQ(count("command_timeout") - timeouts_before, 1u);
  // The cycle that sent the damping frames publishes its snapshot after its replies.
  EXPECT_TRUE(wait_until([&] { return chain_->snapshot().command_timed_out; }, 1.0));
  EXPECT_EQ(chain_->snapshot().lifecycle, ChainLifecycle::kActive);  // not latched
  // The next command resumes tracking from where the joints are.
  std::thread commander([&] { stream(kPose, 2.0); });
  const bool reached = wait_until([&] { return sim_at(kPose, 0.02); }, 2.0);
  commander.join();
  EXPECT_TRUE(reached);
}

TEST_F(ChainOnSim, AMotorErrorDampsTheWholeChainUntilAnExplicitReset) {
  start(yam_motors(), yam_chain(unique_bus_url()));
  ASSERT_TRUE(lifecycle_is(ChainLifecycle::kActive, 5.0)) << chain_->snapshot().message;
  std::atomic<bool> commanding{true};
  std::thread commander([&] {
    while (commanding) {
      chain_->set_targets(targets(kPose));
      std::this_thread::sleep_for(std::chrono::milliseconds(40));
    }
  });
  ASSERT_TRUE(wait_until([&] { return sim_at(kPose, 0.05); }, 3.0));
  const uint64_t lost_before = chain_->snapshot().motors[2].lost_replies;
  ASSERT_TRUE(sim_->inject_fault(3, dm::MotorState::kOverCurrent));
  // Every frame sent from here on gets a reply carrying the fault.
  const int64_t injected_ns = realtime_ns();
  ASSERT_TRUE(lifecycle_is(ChainLifecycle::kError, 1.0));
  EXPECT_NE(chain_->snapshot().message.find("overcurrent"), std::string::npos) << chain_->snapshot().message;
  int64_t damped_ns = 0;
  ASSERT_TRUE(wait_until([&] { return (damped_ns = all_damped_after(injected_ns)) != 0; }, 1.0));
  // Fail-fast, counted in the chain's cycles: the fault must be seen in two consecutive
  // replies (one corrupt frame does not stop the robot), so the two cycles whose replies carry
  // it run position control and the next damps every motor. A reply of the faulty motor that
  // came too late for its cycle is read one cycle later, so each adds one.
  const uint64_t late = chain_->snapshot().motors[2].lost_replies - lost_before;
  const std::size_t cycles = cycles_controlled_between(injected_ns, damped_ns);
  std::printf("damped %.2f ms, %zu position-control cycles after the fault (%llu late replies)\n",
              ns_to_s(damped_ns - injected_ns) * 1e3, cycles, static_cast<unsigned long long>(late));
  EXPECT_LE(cycles, 2u + late) << "fail-fast: every motor damped in the cycle after the confirming reply";
  EXPECT_TRUE(wait_until([&] { return sim_all_damped(3); }, 1.0));
  EXPECT_GE(count("motor_fault"), 1u);
  // The fault goes away on the motor's side; the chain stays in error and damped although
  // commands keep coming: no automatic re-enable.
  sim_->clear_injections();
  const int64_t end = monotonic_ns() + s_to_ns(0.5);
  while (monotonic_ns() < end) {
    ASSERT_EQ(chain_->snapshot().lifecycle, ChainLifecycle::kError);
    ASSERT_TRUE(sim_all_damped(3));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  commanding = false;
  commander.join();
  // Explicit reset: clear error, re-enable, and damping until a command newer than the reset.
  chain_->request_reset();
  ASSERT_TRUE(lifecycle_is(ChainLifecycle::kActive, 5.0)) << chain_->snapshot().message;
  for (const auto& s : sim_->status()) EXPECT_EQ(s.state, static_cast<uint8_t>(dm::MotorState::kEnabled));
  EXPECT_TRUE(wait_until([&] { return sim_all_damped(); }, 1.0));
  std::thread again([&] { stream(kHome, 2.5); });
  const bool reached = wait_until([&] { return sim_at(kHome, 0.03); }, 2.5);
  again.join();
  EXPECT_TRUE(reached);
}

TEST_F(ChainOnSim, LostRepliesAreCountedAndAMotorSilentTooLongStopsTheChain) {
  ChainConfig config = yam_chain(unique_bus_url());
  config.motor_lost_s = 0.05;
  start(yam_motors(), config);
  ASSERT_TRUE(lifecycle_is(ChainLifecycle::kActive, 5.0)) << chain_->snapshot().message;
  ASSERT_TRUE(sim_->drop_next_replies(2, 5));  // 20 ms at 250 Hz: below motor_lost_s (50 ms)
  ASSERT_TRUE(wait_until([&] { return chain_->snapshot().motors[1].lost_replies >= 5; }, 1.0))
      << chain_->snapshot().motors[1].lost_replies;
  EXPECT_GE(count("lost_reply"), 5u);
  EXPECT_EQ(chain_->snapshot().lifecycle, ChainLifecycle::kActive);
  ASSERT_TRUE(sim_->drop_next_replies(2, 40));  // 160 ms of silence
  ASSERT_TRUE(lifecycle_is(ChainLifecycle::kError, 1.0));
  EXPECT_NE(chain_->snapshot().message.find("no reply"), std::string::npos) << chain_->snapshot().message;
  EXPECT_EQ(count("motor_lost"), 1u);
}

TEST_F(ChainOnSim, GarbageAndWrongIdFramesAreIgnored) {
  start(yam_motors(), yam_chain(unique_bus_url()));
  ASSERT_TRUE(lifecycle_is(ChainLifecycle::kActive, 5.0)) << chain_->snapshot().message;
  std::atomic<bool> commanding{true};
  std::thread commander([&] {
    while (commanding) {
      chain_->set_targets(targets(kPose));
      std::this_thread::sleep_for(std::chrono::milliseconds(40));
    }
  });
  for (int k = 0; k < 10; ++k) {
    sim_->emit_garbage(6);
    std::this_thread::sleep_for(std::chrono::milliseconds(15));
  }
  const bool reached = wait_until([&] { return sim_at(kPose, 0.03); }, 3.0);
  commanding = false;
  commander.join();
  EXPECT_TRUE(reached);
  EXPECT_EQ(chain_->snapshot().lifecycle, ChainLifecycle::kActive) << chain_->snapshot().message;
  EXPECT_GT(count("malformed_reply"), 0u);      // wrong length on a master id
  EXPECT_GT(count("feedback_id_mismatch"), 0u);  // random bytes on a master id
  // Frames on ids no motor uses never reach the chain: the bus's receive filters drop them
  // (the kernel's on SocketCAN, the transport's on the userspace bus).
  EXPECT_EQ(count("unexpected_frame"), 0u);
}

TEST_F(ChainOnSim, ABusOffErrorFrameStopsTheChain) {
  start(yam_motors(), yam_chain(unique_bus_url()));
  ASSERT_TRUE(lifecycle_is(ChainLifecycle::kActive, 5.0)) << chain_->snapshot().message;
  // What a CAN controller reports when it goes bus-off (linux/can/error.h: CAN_ERR_BUSOFF),
  // and an error-passive report (CAN_ERR_CRTL, data[1] = CAN_ERR_CRTL_RX_PASSIVE).
  can::CanFrame passive;
  passive.error = true;
  passive.id = 0x004;
  passive.len = 8;
  passive.data[1] = 0x10;
  can::CanFrame bus_off;
  bus_off.error = true;
  bus_off.id = 0x040;
  bus_off.len = 8;
  auto injector = can::open_bus(url_);
  ASSERT_TRUE(injector->send(passive)) << injector->last_error();
  ASSERT_TRUE(wait_until([&] { return count("error_passive") == 1; }, 1.0));
  EXPECT_EQ(chain_->snapshot().lifecycle, ChainLifecycle::kActive);  // counted, not a stop
  ASSERT_TRUE(injector->send(bus_off)) << injector->last_error();
  ASSERT_TRUE(lifecycle_is(ChainLifecycle::kError, 1.0));
  EXPECT_NE(chain_->snapshot().message.find("bus-off"), std::string::npos) << chain_->snapshot().message;
  EXPECT_EQ(count("bus_off"), 1u);
  EXPECT_EQ(count("error_frame"), 2u);
}

TEST_F(ChainOnSim, EStopDampsFromTheNextCycleAndMovingAgainNeedsANewerCommand) {
  const ChainConfig config = yam_chain(unique_bus_url());
  start(yam_motors(), config);
  ASSERT_TRUE(lifecycle_is(ChainLifecycle::kActive, 5.0)) << chain_->snapshot().message;
  stream(kPose, 0.3);
  chain_->set_targets(targets(kPose));
  ASSERT_TRUE(wait_until([&] { return !sim_all_damped(); }, 1.0));
  chain_->set_estop(true);
  const int64_t engaged_ns = realtime_ns();
  int64_t damped_ns = 0;
  ASSERT_TRUE(wait_until([&] { return (damped_ns = all_damped_after(engaged_ns)) != 0; }, 1.0))
      << "not damped within 1 s of the e-stop";
  // The chain reads the e-stop at the start of each cycle: only the cycle in flight may still
  // send position control, every motor is damped in the next one.
  const std::size_t controlled = cycles_controlled_between(engaged_ns, damped_ns);
  std::printf("damped %.2f ms, %zu position-control cycles after the e-stop\n", ns_to_s(damped_ns - engaged_ns) * 1e3,
              controlled);
  EXPECT_LE(controlled, 1u) << "position control went on after the e-stop";
  EXPECT_TRUE(wait_until([&] { return sim_all_damped(); }, 1.0));
  EXPECT_TRUE(wait_until([&] { return chain_->snapshot().estop; }, 1.0));
  // Released: the last command is older than the release, so nothing moves; watched for 25
  // of the chain's cycles rather than for a wall-clock time.
  chain_->set_estop(false);
  const int64_t released_ns = realtime_ns();
  const uint64_t released_cycle = cycles();
  ASSERT_TRUE(wait_until([&] { return cycles() >= released_cycle + 25; }, 1.0));
  EXPECT_EQ(cycles_controlled_between(released_ns, realtime_ns()), 0u) << "released e-stop moved on an old command";
  EXPECT_TRUE(sim_all_damped()) << "released e-stop moved on an old command";
  chain_->set_targets(targets(kPose));
  EXPECT_TRUE(wait_until([&] { return !sim_all_damped(); }, 1.0));
}

TEST_F(ChainOnSim, AJointBeyondItsLimitsStopsTheChain) {
  auto motors = yam_motors();
  motors[1].initial_position_rad = -0.5;  // neck_1's limits are [0, 3.665], margin 0.1
  start(motors, yam_chain(unique_bus_url()));
  ASSERT_TRUE(lifecycle_is(ChainLifecycle::kError, 5.0)) << chain_->snapshot().message;
  EXPECT_NE(chain_->snapshot().message.find("neck_1"), std::string::npos) << chain_->snapshot().message;
  EXPECT_EQ(count("limit_exceeded"), 1u);
  EXPECT_TRUE(wait_until([&] { return sim_all_damped(); }, 1.0));
}

TEST_F(ChainOnSim, RejectsBadTargetsWholeAndCountsThem) {
  start(yam_motors(), yam_chain(unique_bus_url()));
  JointTargets t = targets(kPose);
  t.position_rad[2] = std::nan("");
  EXPECT_EQ(chain_->set_targets(t), TargetResult::kNotFinite);
  t = targets(kPose);
  t.count = 5;
  EXPECT_EQ(chain_->set_targets(t), TargetResult::kWrongCount);
  t = targets(kPose);
  t.use_gains = true;
  t.kp_Nm_per_rad.fill(900.0);
  EXPECT_EQ(chain_->set_targets(t), TargetResult::kGainsOutOfRange);
  t = targets(kPose);
  t.position_rad[1] = 10.0;
  EXPECT_EQ(chain_->set_targets(t), TargetResult::kAccepted);
  EXPECT_EQ(count("target_not_finite"), 1u);
  EXPECT_EQ(count("target_wrong_count"), 1u);
  EXPECT_EQ(count("target_gains_out_of_range"), 1u);
  EXPECT_EQ(count("target_clamped"), 1u);
}

TEST_F(ChainOnSim, StopDampsThenDisablesEveryMotor) {
  start(yam_motors(), yam_chain(unique_bus_url()));
  ASSERT_TRUE(lifecycle_is(ChainLifecycle::kActive, 5.0)) << chain_->snapshot().message;
  stream(kPose, 0.3);
  chain_->stop();
  EXPECT_EQ(chain_->snapshot().lifecycle, ChainLifecycle::kFinalized);
  for (const auto& s : sim_->status()) EXPECT_EQ(s.state, static_cast<uint8_t>(dm::MotorState::kDisabled)) << s.id;
  // The last MIT frames before disable were damping.
  const auto cmds = seen();
  ASSERT_FALSE(cmds.empty());
  EXPECT_EQ(cmds.back().kp_raw, 0u);
}

}  // namespace
}  // namespace egomi::motors::testing
