// IkService: configuration, DDS wiring, the body and head solver threads, the FK publisher.
#include "ik_svc/ik_service.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <thread>

#include "ik_svc/body_solver.hpp"
#include "ik_svc/head_solver.hpp"
#include "ik_svc/joint_jump_guard.hpp"
#include "ik_svc/neck_rate_limits.hpp"
#include "services/config/config_file.hpp"
#include "services/core/clock.hpp"
#include "services/core/share_dir.hpp"
#include "services/dds/topics.hpp"

namespace egomi::ik {
namespace {

namespace topics = dds::topics;

msg::JointCommand make_command(const Eigen::VectorXd& q, int first, int count, int64_t stamp_ns,
                               uint32_t seq) {
  msg::JointCommand cmd;
  cmd.stamp_ns(stamp_ns);
  cmd.seq(seq);
  cmd.count(static_cast<uint8_t>(count));
  for (int i = 0; i < count; ++i) cmd.position_rad()[static_cast<std::size_t>(i)] = q[first + i];
  cmd.use_gains(false);
  return cmd;
}

}  // namespace

IkService::SolverConfig IkService::read_solver(const config::Section& s, const SolverConfig& defaults) {
  using config::Range;
  SolverConfig c;
  c.w_position = s.get<double>("w_position", defaults.w_position, Range::non_negative());
  c.w_rotation = s.get<double>("w_rotation", defaults.w_rotation, Range::non_negative());
  c.lead_s = s.get<double>("lead_s", defaults.lead_s, Range{0.0, 0.2});
  c.options.w_rest = s.get<double>("w_rest", 0.01, Range::non_negative());
  c.options.w_smooth = s.get<double>("w_smooth", 0.1, Range::non_negative());
  c.options.limit_margin_rad = s.get<double>("limit_margin_rad", 0.02, Range{0.0, 0.5});
  c.options.time_budget_s = s.get<double>("time_budget_s", defaults.options.time_budget_s, Range{1e-5, 0.1});
  c.options.max_evaluations = s.get<int>("max_evaluations", 300, Range{1, 100000});
  c.options.algorithm = s.one_of("algorithm", {"lbfgs", "slsqp"}, "lbfgs") == "slsqp"
                            ? IkAlgorithm::kSlsqp : IkAlgorithm::kLbfgs;
  c.options.tolerance_position_m = s.get<double>("tolerance_position_m", 1e-3, Range::positive());
  c.options.tolerance_rotation_rad = s.get<double>("tolerance_rotation_rad", 1e-2, Range::positive());
  return c;
}

void IkService::read_neck_rate_limits(const config::Section& head) {
  // One source for the neck's rate limits: the neck driver's chain, so the solver never
  // plans a motion the driver's interpolator would cut (docs/ik_svc.md).
  std::string path = head.get<std::string>("driver_config", "");
  const std::string section_name = head.get<std::string>("driver_section", "neck_driver");
  const std::string chain_name = head.get<std::string>("driver_chain", "neck");
  if (path.empty()) {
    // This config file's own driver section (sim.yaml), else the driver's file beside it
    // (/etc/egomi/neck_driver.yaml on the robot), else the shipped one.
    const std::filesystem::path own(head.file());
    const auto has_section = [&](const std::filesystem::path& file) {
      if (!std::filesystem::is_regular_file(file)) return false;
      const auto names = config::ConfigFile::load(file).section_names();
      return std::find(names.begin(), names.end(), section_name) != names.end();
    };
    const std::filesystem::path beside = own.parent_path() / (section_name + ".yaml");
    const std::filesystem::path shipped = share_dir() / "config" / (section_name + ".yaml");
    const bool own_file = std::filesystem::is_regular_file(own);  // not so without --config
    path = has_section(own) ? own.string() : own_file && has_section(beside) ? beside.string() : shipped.string();
  }
  if (!std::filesystem::is_regular_file(path)) {
    head.fail("driver_config", "no neck driver configuration at " + path +
                                   " (the head solver takes the neck's velocity and acceleration limits from it)");
  }
  spdlog::info("ik_svc: the neck's velocity and acceleration limits from {} ({}.chains.{})", path, section_name,
               chain_name);
  try {
    const config::ConfigFile driver = config::ConfigFile::load(path);
    const NeckRateLimits limits = neck_rate_limits(
        *scene_, motors::read_chain_config(driver.section(section_name).child("chains").child(chain_name), chain_name));
    neck_velocity_rad_s_ = limits.velocity_rad_s;
    neck_acceleration_rad_s2_ = limits.acceleration_rad_s2;
  } catch (const config::ConfigError& e) {
    head.fail("driver_config", e.what());
  } catch (const std::invalid_argument& e) {
    head.fail("driver_config", path + ": " + e.what());
  }
}

void IkService::configure(const config::Section& section) {
  using config::Range;
  const std::string scene_path = section.get<std::string>("scene", "");
  rate_hz_ = section.get<double>("rate_hz", 50.0, Range{1.0, 1000.0});
  layout_ = math::parse_rot6d_layout(section.one_of("rot6d_layout", {"columns", "rows"}, "columns"));
  const double max_reach_m = section.get<double>("max_reach_m", 2.5, Range::positive());
  const double min_z_m = section.get<double>("min_z_m", -0.2, Range{-10.0, 10.0});
  joint_jump_rad_ = section.get<double>("joint_jump_rad", 0.3, Range::positive());
  target_timeout_s_ = section.get<double>("target_timeout_s", 0.15, Range::positive());
  max_extrapolation_s_ = section.get<double>("max_extrapolation_s", 0.2, Range{0.0, 0.5});
  max_twist_rad_s_ = section.get<double>("max_twist_rad_s", 10.0, Range::positive());
  max_twist_m_s_ = section.get<double>("max_twist_m_s", 3.0, Range::positive());
  warm_start_measured_ = section.one_of("warm_start", {"previous", "measured"}, "previous") == "measured";
  SolverConfig body_defaults;
  body_defaults.options.time_budget_s = 0.4 / rate_hz_;
  body_defaults.lead_s = kDefaultBodyLead_s;
  body_ = read_solver(section.optional_child("body"), body_defaults);
  const config::Section head = section.optional_child("head");
  SolverConfig head_defaults;
  head_defaults.w_position = HeadSolver::kDefaultWPosition;
  head_defaults.w_rotation = HeadSolver::kDefaultWRotation;
  head_defaults.options.time_budget_s = 0.2 / rate_hz_;
  head_defaults.lead_s = kDefaultHeadLead_s;
  head_ = read_solver(head, head_defaults);
  head_torso_measured_ = head.one_of("torso_source", {"solution", "measured"}, "solution") == "measured";
  guard_.emplace(layout_, max_reach_m, min_z_m);
  try {
    scene_.emplace(RobotScene::load(scene_path.empty() ? RobotScene::default_scene_path()
                                                       : std::filesystem::path(scene_path)));
  } catch (const std::invalid_argument& e) {
    section.fail("scene", e.what());
  }
  read_neck_rate_limits(head);
}

math::EeSample IkService::predicted(const Target& target, double lead_s) const {
  const double tau_s = std::clamp(ns_to_s(realtime_ns() - target.stamp_ns) + lead_s, 0.0, max_extrapolation_s_);
  return math::extrapolate(target.sample, target.twist, tau_s);
}

std::optional<IkService::Target> IkService::latest_target() const {
  const std::lock_guard<std::mutex> lock(target_mutex_);
  if (target_.seq == 0) return std::nullopt;
  if (monotonic_ns() - target_received_mono_ns_ > s_to_ns(target_timeout_s_)) return std::nullopt;
  return target_;
}

void IkService::body_loop(dds::Node& node, ShutdownSignal& shutdown) {
  BodySolver solver(*scene_, body_.options, body_.w_position, body_.w_rotation);
  const JointJumpGuard jump_guard(joint_jump_rad_);
  std::array<std::unique_ptr<dds::Writer<msg::JointCommand>>, 3> writers;
  for (std::size_t g = 0; g < 3; ++g) {
    writers[g] = node.writer<msg::JointCommand>(topics::joint_command(kGroupNames[g]), dds::QosProfile::kCommand);
  }
  auto& loop = node.health().add_loop("body_solver", rate_hz_, 2.0);
  auto& solves = node.health().add_loop("body_solve", 0.0, 0.0);  // one iteration per solve
  auto& saturated = node.health().errors().counter("body_saturated");
  auto& jump = node.health().errors().counter("body_joint_jump");
  const double dt_s = 1.0 / rate_hz_;
  Eigen::VectorXd q_cmd;  // last command, empty before the first
  int64_t cmd_stamp_ns = 0;
  uint32_t seq = 0;
  int64_t next_ns = monotonic_ns();
  while (!shutdown.requested()) {
    const int64_t t0 = monotonic_ns();
    const std::optional<Target> target = latest_target();
    const MeasuredSnapshot m = measured_.snapshot();
    const bool measured = m.has(Group::kTorso) && m.has(Group::kArmLeft) && m.has(Group::kArmRight);
    if (target && measured) {
      const Eigen::VectorXd q_meas = m.body_q();
      const Eigen::VectorXd q_prev = q_cmd.size() == 0 ? q_meas : q_cmd;
      const math::EeSample goal = predicted(*target, body_.lead_s);
      const IkResult r = solver.solve(goal.X_WL, goal.X_WR, warm_start_measured_ ? q_meas : q_prev, q_prev, dt_s);
      solves.record(r.solve_time_s);
      if (r.saturated) saturated.increment();
      if (!jump_guard.accept(r.q, q_prev)) {
        jump.increment();  // another branch: hold the last command
      } else {
        q_cmd = r.q;
        cmd_stamp_ns = target->stamp_ns;
        const std::lock_guard<std::mutex> lock(torso_mutex_);
        torso_solution_ = q_cmd.head<kTorsoDof>();
      }
      residuals_.body_left_mm = 1e3 * r.position_error_m[0];
      residuals_.body_right_mm = 1e3 * r.position_error_m[1];
      residuals_.body_ms = 1e3 * r.solve_time_s;
    }
    if (q_cmd.size() != 0 && target) {  // no fresh target: silence, so the drivers damp
      const int firsts[3] = {0, kLeftArmOffset, kRightArmOffset};
      for (std::size_t g = 0; g < 3; ++g) {
        if (!writers[g]->write(make_command(q_cmd, firsts[g], kGroupSizes[g], cmd_stamp_ns, seq))) {
          node.health().errors().count("write_failed");
        }
      }
      ++seq;
    }
    loop.record(ns_to_s(monotonic_ns() - t0));
    next_ns += s_to_ns(dt_s);
    shutdown.wait_for(ns_to_s(next_ns - monotonic_ns()));
  }
}

void IkService::head_loop(dds::Node& node, ShutdownSignal& shutdown) {
  HeadSolver solver(*scene_, head_.options, head_.w_position, head_.w_rotation);
  solver.solver().set_rate_limits(neck_velocity_rad_s_, neck_acceleration_rad_s2_);
  const JointJumpGuard jump_guard(joint_jump_rad_);
  auto writer = node.writer<msg::JointCommand>(topics::joint_command("neck"), dds::QosProfile::kCommand);
  auto& loop = node.health().add_loop("head_solver", rate_hz_, 2.0);
  auto& solves = node.health().add_loop("head_solve", 0.0, 0.0);  // one iteration per solve
  auto& saturated = node.health().errors().counter("head_saturated");
  auto& jump = node.health().errors().counter("head_joint_jump");
  const double dt_s = 1.0 / rate_hz_;
  Eigen::VectorXd q_cmd;
  Eigen::VectorXd v_cmd = Eigen::VectorXd::Zero(kNeckDof);  // velocity of the commands
  int64_t cmd_stamp_ns = 0;
  uint32_t seq = 0;
  int64_t next_ns = monotonic_ns();
  while (!shutdown.requested()) {
    const int64_t t0 = monotonic_ns();
    const std::optional<Target> target = latest_target();
    const MeasuredSnapshot m = measured_.snapshot();
    Eigen::VectorXd q_torso;
    if (!head_torso_measured_) {
      const std::lock_guard<std::mutex> lock(torso_mutex_);
      q_torso = torso_solution_;
    }
    if (q_torso.size() == 0 && m.has(Group::kTorso)) q_torso = m.q[0];
    if (target && m.has(Group::kNeck) && q_torso.size() == kTorsoDof) {
      const Eigen::VectorXd& q_meas = m.q[3];
      const Eigen::VectorXd q_prev = q_cmd.size() == 0 ? q_meas : q_cmd;
      const math::EeSample goal = predicted(*target, head_.lead_s);
      const IkResult r = solver.solve(goal.X_WH, q_torso, warm_start_measured_ ? q_meas : q_prev, q_prev, dt_s,
                                      q_cmd.size() == 0 ? Eigen::VectorXd::Zero(kNeckDof) : v_cmd);
      solves.record(r.solve_time_s);
      if (r.saturated) saturated.increment();
      if (!jump_guard.accept(r.q, q_prev)) {
        jump.increment();
        v_cmd.setZero();
      } else {
        v_cmd = (r.q - q_prev) / dt_s;
        q_cmd = r.q;
        cmd_stamp_ns = target->stamp_ns;
      }
      residuals_.head_mm = 1e3 * r.position_error_m[0];
      residuals_.head_ms = 1e3 * r.solve_time_s;
    }
    if (q_cmd.size() != 0 && target) {  // no fresh target: silence, so the drivers damp
      if (!writer->write(make_command(q_cmd, 0, kNeckDof, cmd_stamp_ns, seq++))) {
        node.health().errors().count("write_failed");
      }
    }
    loop.record(ns_to_s(monotonic_ns() - t0));
    next_ns += s_to_ns(dt_s);
    shutdown.wait_for(ns_to_s(next_ns - monotonic_ns()));
  }
}

void IkService::fk_loop(dds::Node& node, ShutdownSignal& shutdown) {
  auto writer = node.writer<msg::EeState>(std::string(topics::kStateEe), dds::QosProfile::kSensor);
  auto& loop = node.health().add_loop("fk_publisher", rate_hz_, 2.0);
  const double dt_s = 1.0 / rate_hz_;
  std::array<uint64_t, 4> published_updates{};
  uint32_t seq = 0;
  int64_t next_ns = monotonic_ns();
  int64_t next_message_ns = next_ns;
  while (!shutdown.requested()) {
    const int64_t t0 = monotonic_ns();
    const MeasuredSnapshot m = measured_.snapshot();
    const bool all = m.has(Group::kTorso) && m.has(Group::kArmLeft) && m.has(Group::kArmRight) &&
                     m.has(Group::kNeck);
    if (all && m.updates != published_updates) {
      published_updates = m.updates;
      const Eigen::VectorXd q_body = m.body_q();
      math::EeSample s;
      s.X_WL = scene_->X_WL(q_body);
      s.X_WR = scene_->X_WR(q_body);
      s.X_WH = scene_->X_WC(m.q[0], m.q[3]);
      s.grip_left = m.grip_left;
      s.grip_right = m.grip_right;
      msg::EeState out;
      out.stamp_ns(*std::min_element(m.stamp_ns.begin(), m.stamp_ns.end()));
      out.seq(seq++);
      out.layout(layout_ == math::Rot6dLayout::kColumns ? msg::ROT6D_COLUMNS : msg::ROT6D_ROWS);
      const math::EeVector v = math::pack_ee(s, layout_);  // finite: inputs were checked
      for (int i = 0; i < math::kEeDim; ++i) out.ee()[static_cast<std::size_t>(i)] = v[i];
      if (!writer->write(out)) node.health().errors().count("write_failed");
    }
    if (t0 >= next_message_ns) {
      next_message_ns = t0 + s_to_ns(1.0);
      node.health().set_message(fmt::format(
          "body err L {:.2f} R {:.2f} mm in {:.3f} ms; head err {:.2f} mm in {:.3f} ms",
          residuals_.body_left_mm.load(), residuals_.body_right_mm.load(), residuals_.body_ms.load(),
          residuals_.head_mm.load(), residuals_.head_ms.load()));
    }
    loop.record(ns_to_s(monotonic_ns() - t0));
    next_ns += s_to_ns(dt_s);
    shutdown.wait_for(ns_to_s(next_ns - monotonic_ns()));
  }
}

int IkService::run(dds::Node& node, ShutdownSignal& shutdown) {
  auto& errors = node.health().errors();
  auto& bad_state = errors.counter("bad_joint_state");
  auto& bad_grip = errors.counter("bad_gripper_state");
  auto target_reader = node.reader<msg::EeTarget>(
      std::string(topics::kTargetEe), dds::QosProfile::kCommand,
      [&](const msg::EeTarget& t, const dds::SampleMeta&) {
        math::EeVector ee;
        for (int i = 0; i < math::kEeDim; ++i) ee[i] = t.ee()[static_cast<std::size_t>(i)];
        const math::Rot6dLayout layout =
            t.layout() == msg::ROT6D_ROWS ? math::Rot6dLayout::kRows : math::Rot6dLayout::kColumns;
        const TargetCheck check = guard_->check(ee, layout);
        if (!check.sample) {
          errors.count(std::string(check.reason));  // the last command is held
          return;
        }
        const math::EeTwist twist = math::unpack_twist(t.twist_W().data());
        if (!math::is_finite(twist)) {
          errors.count("non_finite_target");
          return;
        }
        for (const math::Vector6d& V : twist.V_W) {
          if (V.head<3>().norm() > max_twist_rad_s_ || V.tail<3>().norm() > max_twist_m_s_) {
            errors.count("absurd_twist");
            return;
          }
        }
        const std::lock_guard<std::mutex> lock(target_mutex_);
        target_.sample = *check.sample;
        target_.twist = twist;
        target_.stamp_ns = t.stamp_ns();
        ++target_.seq;
        target_received_mono_ns_ = monotonic_ns();
      });
  std::vector<std::unique_ptr<dds::Reader<msg::JointState>>> state_readers;
  for (std::size_t g = 0; g < 4; ++g) {
    state_readers.push_back(node.reader<msg::JointState>(
        topics::joint_state(kGroupNames[g]), dds::QosProfile::kSensor,
        [&, g](const msg::JointState& s, const dds::SampleMeta&) {
          if (!measured_.set_joints(static_cast<Group>(g), s.position_rad().data(), s.count(), s.stamp_ns())) {
            bad_state.increment();
          }
        }));
  }
  std::vector<std::unique_ptr<dds::Reader<msg::GripperState>>> grip_readers;
  for (const bool left : {true, false}) {
    grip_readers.push_back(node.reader<msg::GripperState>(
        topics::gripper_state(left ? "left" : "right"), dds::QosProfile::kSensor,
        [&, left](const msg::GripperState& s, const dds::SampleMeta&) {
          if (!measured_.set_grip(left, s.closure())) bad_grip.increment();
        }));
  }
  std::thread body([&] { body_loop(node, shutdown); });
  std::thread head([&] { head_loop(node, shutdown); });
  node.ready();
  spdlog::info("ik_svc: body and head solvers at {} Hz", rate_hz_);
  fk_loop(node, shutdown);
  body.join();
  head.join();
  return 0;
}

}  // namespace egomi::ik
