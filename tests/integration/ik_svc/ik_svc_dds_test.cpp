// ik_svc as a real process over real Fast DDS: measured joints and a reachable target/ee in,
// joint commands for all four groups out, converging to the target within the limits;
// state/ee is the FK of the measured joints stamped with their measurement time; a NaN
// target is rejected, counted on health, and the last command held; without targets the
// commands stop (so the drivers damp). Nothing is left in
// /dev/shm after a clean stop.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <optional>
#include <filesystem>
#include <fstream>
#include <atomic>
#include <mutex>

#include "ik_svc/measured_state.hpp"
#include "ik_svc/robot_scene.hpp"
#include "services/core/clock.hpp"
#include "services/dds/reader.hpp"
#include "services/dds/topics.hpp"
#include "services/dds/writer.hpp"
#include "services/math/ee_vector.hpp"
#include "tests/support/dds_harness.hpp"
#include "tests/support/process.hpp"

namespace egomi::ik {
namespace {

namespace topics = dds::topics;
using dds::QosProfile;

struct Observed {
  std::mutex mutex;
  std::array<Eigen::VectorXd, 4> command;
  std::array<int, 4> commands{};
  msg::EeState state{};
  int states = 0;
  uint64_t nan_rejections = 0;
};

msg::JointState joint_state(const Eigen::VectorXd& q, int64_t stamp_ns) {
  msg::JointState s;
  s.stamp_ns(stamp_ns);
  s.count(static_cast<uint8_t>(q.size()));
  for (int i = 0; i < q.size(); ++i) s.position_rad()[static_cast<std::size_t>(i)] = q[i];
  return s;
}

// The three effector poses of the robot at (q_body, q_neck).
math::EeSample fk_sample(const RobotScene& scene, const Eigen::VectorXd& q_body, const Eigen::VectorXd& q_neck) {
  math::EeSample s;
  s.X_WL = scene.X_WL(q_body);
  s.X_WR = scene.X_WR(q_body);
  s.X_WH = scene.X_WC(q_body.head<kTorsoDof>(), q_neck);
  return s;
}

// The test's side of ik_svc's topics: a command reader per group (the latest command and the
// count in `seen`), a joint-state writer per group and the target writer.
struct IkPeer {
  explicit IkPeer(const testing::DomainLease& domain)
      : participant(dds::Participant::create(testing::localhost_options(domain.id(), "test"))) {
    for (std::size_t g = 0; g < 4; ++g) {
      cmd_readers.push_back(std::make_unique<dds::Reader<msg::JointCommand>>(
          participant, topics::joint_command(kGroupNames[g]), QosProfile::kCommand,
          [this, g](const msg::JointCommand& c, const dds::SampleMeta&) {
            const std::lock_guard<std::mutex> lock(seen.mutex);
            Eigen::VectorXd q(c.count());
            for (int i = 0; i < c.count(); ++i) q[i] = c.position_rad()[static_cast<std::size_t>(i)];
            seen.command[g] = q;
            ++seen.commands[g];
          }));
      state_writers.push_back(std::make_unique<dds::Writer<msg::JointState>>(
          participant, topics::joint_state(kGroupNames[g]), QosProfile::kSensor));
    }
    target_writer = std::make_unique<dds::Writer<msg::EeTarget>>(participant, std::string(topics::kTargetEe),
                                                                 QosProfile::kCommand);
  }

  std::shared_ptr<dds::Participant> participant;
  Observed seen;
  std::vector<std::unique_ptr<dds::Reader<msg::JointCommand>>> cmd_readers;
  std::vector<std::unique_ptr<dds::Writer<msg::JointState>>> state_writers;
  std::unique_ptr<dds::Writer<msg::EeTarget>> target_writer;
};

TEST(IkSvcDdsTest, TargetInJointCommandsOutAndFkStateWithMeasurementStamps) {
  const RobotScene scene = RobotScene::load(RobotScene::default_scene_path());
  const testing::ShmSnapshot shm;
  const testing::DomainLease domain;
  // Measured pose: mid-limits. Target: FK of a nearby configuration (reachable).
  const Eigen::VectorXd q_body = 0.5 * (scene.body_lower() + scene.body_upper());
  const Eigen::VectorXd q_neck = 0.5 * (scene.neck_lower() + scene.neck_upper());
  Eigen::VectorXd q_goal = q_body, q_goal_neck = q_neck;
  q_goal.array() += 0.05;
  q_goal_neck.array() -= 0.05;
  const math::EeSample goal = fk_sample(scene, q_goal, q_goal_neck);
  const math::EeVector goal_v = math::pack_ee(goal);
  {
    testing::Process svc(testing::project_binary("egomi_ik_svc"), {"--domain", domain.str()});
    IkPeer peer(domain);
    auto& participant = peer.participant;
    auto& seen = peer.seen;
    auto& cmd_readers = peer.cmd_readers;
    auto& state_writers = peer.state_writers;
    auto& target_writer = *peer.target_writer;
    dds::Reader<msg::EeState> state_reader(participant, std::string(topics::kStateEe), QosProfile::kSensor,
                                           [&](const msg::EeState& s, const dds::SampleMeta&) {
                                             const std::lock_guard<std::mutex> lock(seen.mutex);
                                             seen.state = s;
                                             ++seen.states;
                                           });
    dds::Reader<msg::Health> health_reader(participant, std::string(topics::kHealth), QosProfile::kSensor,
                                           [&](const msg::Health& h, const dds::SampleMeta&) {
                                             for (const auto& e : h.errors()) {
                                               if (e.reason() == "non_finite_target") {
                                                 const std::lock_guard<std::mutex> lock(seen.mutex);
                                                 seen.nan_rejections = e.count();
                                               }
                                             }
                                           });
    ASSERT_TRUE(target_writer.wait_for_readers(1, 15.0)) << svc.stderr_text();
    const int64_t measured_stamp_ns = realtime_ns();
    const std::array<Eigen::VectorXd, 4> q_groups = {q_body.head<6>(), q_body.segment<7>(6),
                                                     q_body.segment<7>(13), q_neck};
    msg::EeTarget target;
    target.seq(1);
    for (int i = 0; i < math::kEeDim; ++i) target.ee()[static_cast<std::size_t>(i)] = goal_v[i];
    const auto publish_all = [&](bool with_target) {
      for (std::size_t g = 0; g < 4; ++g) state_writers[g]->write(joint_state(q_groups[g], measured_stamp_ns));
      if (with_target) {
        target.stamp_ns(realtime_ns());
        target_writer.write(target);
      }
    };
    // Commands converge: the FK of the latest commands reaches the goal within 1 mm.
    const auto converged = [&] {
      const std::lock_guard<std::mutex> lock(seen.mutex);
      if (std::min({seen.commands[0], seen.commands[1], seen.commands[2], seen.commands[3]}) == 0) return false;
      Eigen::VectorXd q(20);
      q << seen.command[0], seen.command[1], seen.command[2];
      const double err_l = (scene.X_WL(q).translation() - goal.X_WL.translation()).norm();
      const double err_r = (scene.X_WR(q).translation() - goal.X_WR.translation()).norm();
      const double err_h = (scene.X_WC(q.head<6>(), seen.command[3]).translation() - goal.X_WH.translation()).norm();
      return err_l < 1e-3 && err_r < 1e-3 && err_h < 1e-3;
    };
    ASSERT_TRUE(testing::wait_until([&] { publish_all(true); return converged(); }, 20.0, 0.02))
        << svc.stderr_text();
    {
      const std::lock_guard<std::mutex> lock(seen.mutex);
      Eigen::VectorXd q(20);
      q << seen.command[0], seen.command[1], seen.command[2];
      EXPECT_TRUE((q.array() >= scene.body_lower().array()).all() && (q.array() <= scene.body_upper().array()).all());
      ASSERT_GT(seen.states, 0);
      EXPECT_EQ(seen.state.stamp_ns(), measured_stamp_ns);
      math::EeVector v;
      for (int i = 0; i < math::kEeDim; ++i) v[i] = seen.state.ee()[static_cast<std::size_t>(i)];
      const math::EeSample fk = math::unpack_ee(v);
      EXPECT_LE((fk.X_WL.matrix() - scene.X_WL(q_body).matrix()).cwiseAbs().maxCoeff(), 1e-9);
      EXPECT_LE((fk.X_WH.matrix() - scene.X_WC(q_body.head<6>(), q_neck).matrix()).cwiseAbs().maxCoeff(), 1e-9);
    }
    // A NaN target is rejected and counted; the command stays where it was.
    Eigen::VectorXd held;
    {
      const std::lock_guard<std::mutex> lock(seen.mutex);
      held = seen.command[2];
    }
    target.ee()[static_cast<std::size_t>(math::kRightPos)] = std::nan("");
    ASSERT_TRUE(testing::wait_until([&] {
      publish_all(true);
      const std::lock_guard<std::mutex> lock(seen.mutex);
      return seen.nan_rejections > 0;
    }, 10.0, 0.02)) << svc.stderr_text();
    {
      const std::lock_guard<std::mutex> lock(seen.mutex);
      EXPECT_LE((seen.command[2] - held).cwiseAbs().maxCoeff(), 1e-6) << "command moved on a NaN target";
    }
    // No target for target_timeout_s (0.15 s): no command at all, so the drivers damp. The
    // joint states keep coming, as they do when only the gateway is gone.
    const auto total_commands = [&] {
      const std::lock_guard<std::mutex> lock(seen.mutex);
      return seen.commands[0] + seen.commands[1] + seen.commands[2] + seen.commands[3];
    };
    const int64_t targets_stopped_ns = monotonic_ns();
    int last_total = total_commands();
    int64_t last_change_ns = targets_stopped_ns;
    ASSERT_TRUE(testing::wait_until([&] {
      publish_all(false);
      const int now_total = total_commands();
      if (now_total != last_total) {
        last_total = now_total;
        last_change_ns = monotonic_ns();
      }
      return monotonic_ns() - last_change_ns > s_to_ns(0.5);
    }, 5.0, 0.02)) << "joint commands kept coming without a target";
    EXPECT_LE(ns_to_s(last_change_ns - targets_stopped_ns), 0.15 + 0.1) << "commands went on for too long";
    cmd_readers.clear();
    EXPECT_EQ(svc.terminate(10.0), std::optional<int>(0)) << svc.stderr_text();
  }
  EXPECT_EQ(shm.added(), std::vector<std::string>{}) << "left in /dev/shm after a clean stop";
}

// Latency compensation: a target that carries a twist is solved ahead of its stamp, by at least
// the solver's lead (0.04 s head, 0.03 s body) and at most max_extrapolation_s (0.2 s); a
// target without a twist is solved as it is. The head yaws at 1 rad/s, the left hand rises
// at 0.1 m/s; the robot is measured at its nominal posture.
TEST(IkSvcDdsTest, ATargetWithATwistIsSolvedAheadByTheLead) {
  const RobotScene scene = RobotScene::load(RobotScene::default_scene_path());
  const testing::DomainLease domain;
  const Eigen::VectorXd q_body = scene.body_nominal();
  const Eigen::VectorXd q_neck = scene.neck_nominal();
  const math::EeSample goal = fk_sample(scene, q_body, q_neck);
  const math::EeVector goal_v = math::pack_ee(goal);
  testing::Process svc(testing::project_binary("egomi_ik_svc"), {"--domain", domain.str()});
  IkPeer peer(domain);
  auto& participant = peer.participant;
  auto& seen = peer.seen;
  auto& state_writers = peer.state_writers;
  auto& target_writer = *peer.target_writer;
  ASSERT_TRUE(target_writer.wait_for_readers(1, 15.0)) << svc.stderr_text();
  const std::array<Eigen::VectorXd, 4> q_groups = {q_body.head<6>(), q_body.segment<7>(6), q_body.segment<7>(13), q_neck};
  msg::EeTarget target;
  target.seq(1);
  for (int i = 0; i < math::kEeDim; ++i) target.ee()[static_cast<std::size_t>(i)] = goal_v[i];
  const auto publish = [&] {
    for (std::size_t g = 0; g < 4; ++g) state_writers[g]->write(joint_state(q_groups[g], realtime_ns()));
    target.stamp_ns(realtime_ns());
    target_writer.write(target);
  };
  // How far ahead the commands are: the head's yaw from the target (s at 1 rad/s) and the left
  // hand's rise (s at 0.1 m/s); nullopt before commands of every group.
  const auto ahead_s = [&]() -> std::optional<std::pair<double, double>> {
    const std::lock_guard<std::mutex> lock(seen.mutex);
    if (std::min({seen.commands[0], seen.commands[1], seen.commands[2], seen.commands[3]}) == 0) return std::nullopt;
    Eigen::VectorXd q(20);
    q << seen.command[0], seen.command[1], seen.command[2];
    const Eigen::Matrix3d R = scene.X_WC(q.head<6>(), seen.command[3]).linear() * goal.X_WH.linear().transpose();
    const double yaw_rad = std::atan2(R(1, 0), R(0, 0));
    const double rise_m = scene.X_WL(q).translation().z() - goal.X_WL.translation().z();
    return std::make_pair(yaw_rad / 1.0, rise_m / 0.1);
  };
  // Without a twist: the commands settle on the target itself.
  ASSERT_TRUE(testing::wait_until([&] {
    publish();
    const auto a = ahead_s();
    return a && std::abs(a->first) < 1e-3 && std::abs(a->second) < 1e-3;
  }, 20.0, 0.02)) << svc.stderr_text();
  // With a twist: ahead by at least the lead, at most the extrapolation bound.
  target.twist_W()[14] = 1.0;  // w_H about z, rad/s
  target.twist_W()[5] = 0.1;   // v_L along z, m/s
  std::pair<double, double> last{0.0, 0.0};
  ASSERT_TRUE(testing::wait_until([&] {
    publish();
    const auto a = ahead_s();
    if (a) last = *a;
    return a && a->first > 0.04 - 0.005 && a->second > 0.03 - 0.005;
  }, 20.0, 0.02)) << "head " << last.first << " s, left hand " << last.second << " s ahead\n" << svc.stderr_text();
  EXPECT_LT(last.first, 0.2 + 0.005);
  EXPECT_LT(last.second, 0.2 + 0.005);
  // A twist nobody could mean is rejected like any bad target.
  target.twist_W()[14] = 100.0;
  uint64_t absurd = 0;
  dds::Reader<msg::Health> health_reader(participant, std::string(topics::kHealth), QosProfile::kSensor,
                                         [&](const msg::Health& h, const dds::SampleMeta&) {
                                           for (const auto& e : h.errors()) {
                                             if (e.reason() == "absurd_twist") {
                                               const std::lock_guard<std::mutex> lock(seen.mutex);
                                               absurd = e.count();
                                             }
                                           }
                                         });
  ASSERT_TRUE(testing::wait_until([&] {
    publish();
    const std::lock_guard<std::mutex> lock(seen.mutex);
    return absurd > 0;
  }, 10.0, 0.02)) << svc.stderr_text();
  peer.cmd_readers.clear();
  EXPECT_EQ(svc.terminate(10.0), std::optional<int>(0)) << svc.stderr_text();
}

TEST(IkSvcDdsTest, ABadSceneOrKeyIsAConfigurationErrorAtStartUp) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("egomi-ik-config-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "bad_scene.yaml") << "ik_svc:\n  scene: /nonexistent/egomi_scene.yaml\n";
  std::ofstream(dir / "typo.yaml") << "ik_svc:\n  body:\n    w_positon: 3\n";
  std::ofstream(dir / "good.yaml") << "ik_svc:\n  rate_hz: 100\n  head:\n    torso_source: measured\n";
  for (const char* name : {"bad_scene.yaml", "typo.yaml"}) {
    testing::Process svc(testing::project_binary("egomi_ik_svc"),
                         {"--config", (dir / name).string(), "--check-config"});
    EXPECT_EQ(svc.wait_exit(20.0), std::optional<int>(2)) << name << "\n" << svc.stderr_text();
  }
  testing::Process typo(testing::project_binary("egomi_ik_svc"),
                        {"--config", (dir / "typo.yaml").string(), "--check-config"});
  ASSERT_EQ(typo.wait_exit(20.0), std::optional<int>(2));
  EXPECT_NE(typo.stderr_text().find("ik_svc.body.w_positon"), std::string::npos) << typo.stderr_text();
  testing::Process good(testing::project_binary("egomi_ik_svc"),
                        {"--config", (dir / "good.yaml").string(), "--check-config"});
  EXPECT_EQ(good.wait_exit(20.0), std::optional<int>(0)) << good.stderr_text();
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace egomi::ik
