// Reads and checks a motor chain's configuration (chain_config.hpp).
#include "services/motors/chain_config.hpp"

#include <set>
#include <string>

namespace egomi::motors {

namespace {

using config::Range;
using config::Section;

std::vector<std::string> model_names() {
  std::vector<std::string> names;
  for (auto m : {can::dm::MotorModel::kDM4310, can::dm::MotorModel::kDM4340,
                 can::dm::MotorModel::kDM3507, can::dm::MotorModel::kDM8009,
                 can::dm::MotorModel::kDM6248}) {
    names.emplace_back(can::dm::model_name(m));
  }
  return names;
}

MotorConfig read_motor(const Section& s) {
  MotorConfig m;
  m.joint = s.require<std::string>("name");
  m.id = s.require<uint32_t>("id", Range{1, 0x7EF});
  m.master_id = s.get<uint32_t>("master_id", m.id + 0x10, Range{1, 0x7FE});
  const std::string model = s.require_one_of("model", model_names());
  m.model = *can::dm::parse_model(model);
  m.min_rad = s.require<double>("min_rad");
  m.max_rad = s.require<double>("max_rad");
  if (!(m.min_rad < m.max_rad)) {
    s.fail("max_rad", "max_rad (" + std::to_string(m.max_rad) + ") must be above min_rad (" +
                          std::to_string(m.min_rad) + ")");
  }
  m.kp_Nm_per_rad = s.require<double>("kp_Nm_per_rad", Range{0.0, can::dm::kKpMax_Nm_per_rad});
  m.kd_Nm_s_per_rad = s.require<double>("kd_Nm_s_per_rad", Range{0.0, can::dm::kKdMax_Nm_s_per_rad});
  m.damping_kd_Nm_s_per_rad =
      s.get<double>("damping_kd_Nm_s_per_rad", m.kd_Nm_s_per_rad > 0 ? m.kd_Nm_s_per_rad : 1.0,
                    Range{0.0, can::dm::kKdMax_Nm_s_per_rad, true, false});
  m.max_velocity_rad_s = s.get<double>("max_velocity_rad_s", 2.0, Range::positive());
  m.max_acceleration_rad_s2 = s.get<double>("max_acceleration_rad_s2", 20.0, Range::positive());
  m.max_torque_Nm = s.get<double>("max_torque_Nm", 0.0, Range::non_negative());
  const int direction = s.get<int>("direction", 1);
  if (direction != 1 && direction != -1) s.fail("direction", "direction must be 1 or -1");
  m.direction = direction;
  m.offset_rad = s.get<double>("offset_rad", 0.0);
  if (s.has("home_rad")) {
    const double home_rad = s.require<double>("home_rad");
    if (home_rad < m.min_rad || home_rad > m.max_rad) {
      s.fail("home_rad", "home_rad (" + std::to_string(home_rad) +
                             ") must be inside the joint's limits [" + std::to_string(m.min_rad) +
                             ", " + std::to_string(m.max_rad) + "]");
    }
    m.home_rad = home_rad;
  }
  return m;
}

}  // namespace

ChainConfig read_chain_config(const Section& s, const std::string& group) {
  ChainConfig c;
  c.group = group;
  c.bus_url = s.require<std::string>("bus");
  c.rate_hz = s.get<double>("rate_hz", c.rate_hz, Range{1.0, 5000.0});
  c.command_timeout_s = s.get<double>("command_timeout_s", c.command_timeout_s, Range::positive());
  c.reply_timeout_s = s.get<double>("reply_timeout_s", c.reply_timeout_s, Range{1e-4, 0.1});
  c.motor_lost_s = s.get<double>("motor_lost_s", c.motor_lost_s, Range::positive());
  c.limit_margin_rad = s.get<double>("limit_margin_rad", c.limit_margin_rad, Range::non_negative());
  c.motor_timeout_s = s.get<double>("motor_timeout_s", c.motor_timeout_s, Range{0.0, 10.0});
  c.register_timeout_s = s.get<double>("register_timeout_s", c.register_timeout_s, Range{1e-3, 1.0});
  c.startup_retry_s = s.get<double>("startup_retry_s", c.startup_retry_s, Range::positive());
  c.stop_damping_s = s.get<double>("stop_damping_s", c.stop_damping_s, Range::non_negative());
  c.realtime_priority = s.get<int>("realtime_priority", c.realtime_priority, Range{0, 99});
  c.homing_velocity_rad_s =
      s.get<double>("homing_velocity_rad_s", c.homing_velocity_rad_s, Range::positive());
  c.home_tolerance_rad =
      s.get<double>("home_tolerance_rad", c.home_tolerance_rad, Range::positive());
  if (c.reply_timeout_s >= 1.0 / c.rate_hz) {
    s.fail("reply_timeout_s", "reply_timeout_s must be shorter than one loop period (" +
                                  std::to_string(1.0 / c.rate_hz) + " s at " + std::to_string(c.rate_hz) + " Hz)");
  }
  if (c.motor_lost_s * c.rate_hz < 2.0) {
    s.fail("motor_lost_s", "motor_lost_s must span at least two loop periods (" +
                               std::to_string(2.0 / c.rate_hz) + " s at " +
                               std::to_string(c.rate_hz) + " Hz)");
  }
  const auto joints = s.children("joints");
  if (joints.empty() || joints.size() > kMaxMotorsPerChain) {
    s.fail("joints", "a chain has 1 to " + std::to_string(kMaxMotorsPerChain) + " joints, found " +
                         std::to_string(joints.size()));
  }
  std::set<uint32_t> ids;
  std::set<std::string> names;
  for (const auto& j : joints) {
    MotorConfig m = read_motor(j);
    if (!names.insert(m.joint).second) j.fail("name", "joint '" + m.joint + "' appears twice");
    for (uint32_t id : {m.id, m.master_id}) {
      if (!ids.insert(id).second) {
        j.fail("id", "CAN id " + std::to_string(id) + " is used twice on bus " + c.bus_url);
      }
    }
    c.motors.push_back(std::move(m));
  }
  // Homing moves every joint at once along one line, so a home is needed for every joint or
  // for none.
  for (std::size_t i = 1; i < c.motors.size(); ++i) {
    if (c.motors[i].home_rad.has_value() != c.motors[0].home_rad.has_value()) {
      const auto& with = c.motors[i].home_rad ? c.motors[i] : c.motors[0];
      const auto& without = c.motors[i].home_rad ? c.motors[0] : c.motors[i];
      joints[c.motors[i].home_rad ? 0 : i].fail(
          "home_rad", "home_rad is set on every joint of a chain or on none: '" + with.joint +
                          "' has one, '" + without.joint + "' has none");
    }
  }
  return c;
}

}  // namespace egomi::motors
