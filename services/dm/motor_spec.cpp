// Implementation of the simulator's motor lists (motor_spec.hpp).
#include "services/dm/motor_spec.hpp"

#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>

namespace egomi::can::dm {

namespace {

std::string trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return std::string(s.substr(first, last - first + 1));
}

uint16_t parse_id(const std::string& text, const std::string& entry) {
  char* end = nullptr;
  const unsigned long value = std::strtoul(text.c_str(), &end, 0);
  if (text.empty() || *end != '\0' || value < 1 || value >= kRegisterId) {
    throw MotorSpecError("motor entry '" + entry + "': id '" + text + "' is not an integer in 1..0x7FE");
  }
  return static_cast<uint16_t>(value);
}

MotorConfig with(const MotorConfig& defaults, uint16_t id, MotorModel model) {
  MotorConfig c = defaults;
  c.id = id;
  c.master_id = static_cast<uint16_t>(id + 0x10);
  c.model = model;
  return c;
}

}  // namespace

std::vector<MotorConfig> parse_motor_list(std::string_view spec, const MotorConfig& defaults) {
  std::vector<MotorConfig> out;
  std::set<uint16_t> ids;
  std::size_t start = 0;
  while (start <= spec.size()) {
    const auto comma = spec.find(',', start);
    const std::string entry = trim(spec.substr(start, comma == std::string_view::npos ? spec.npos : comma - start));
    start = comma == std::string_view::npos ? spec.size() + 1 : comma + 1;
    if (entry.empty()) throw MotorSpecError("motor list '" + std::string(spec) + "': empty entry");
    std::vector<std::string> parts;
    std::size_t p = 0;
    while (true) {
      const auto colon = entry.find(':', p);
      parts.push_back(trim(std::string_view(entry).substr(p, colon == std::string::npos ? entry.npos : colon - p)));
      if (colon == std::string::npos) break;
      p = colon + 1;
    }
    if (parts.size() < 2 || parts.size() > 3) {
      throw MotorSpecError("motor entry '" + entry + "': expected ID:MODEL or ID:MODEL:MASTER_ID");
    }
    const uint16_t id = parse_id(parts[0], entry);
    const auto model = parse_model(parts[1]);
    if (!model) {
      throw MotorSpecError("motor entry '" + entry + "': unknown model '" + parts[1] +
                           "' (DM4310, DM4340, DM3507, DM8009, DM6248)");
    }
    MotorConfig c = with(defaults, id, *model);
    if (parts.size() == 3) c.master_id = parse_id(parts[2], entry);
    if (!ids.insert(id).second) throw MotorSpecError("motor entry '" + entry + "': id listed twice");
    out.push_back(c);
  }
  return out;
}

std::vector<MotorConfig> preset_motor_list(std::string_view preset, const MotorConfig& defaults) {
  if (preset == "yam") return parse_motor_list("1:DM4340,2:DM4340,3:DM4340,4:DM4310,5:DM4310,6:DM4310", defaults);
  if (preset == "yam_gripper") {
    return parse_motor_list("1:DM4340,2:DM4340,3:DM4340,4:DM4310,5:DM4310,6:DM4310,7:DM4310", defaults);
  }
  if (preset == "openarm") {
    return parse_motor_list("1:DM8009,2:DM8009,3:DM4340,4:DM4340,5:DM4310,6:DM4310,7:DM4310,8:DM4310", defaults);
  }
  throw MotorSpecError("unknown preset '" + std::string(preset) + "' (yam, yam_gripper, openarm)");
}

std::string describe_motor_list(const std::vector<MotorConfig>& motors) {
  std::string out;
  char buf[64];
  for (const auto& m : motors) {
    std::snprintf(buf, sizeof buf, "%s0x%02X %s (master 0x%02X)", out.empty() ? "" : ", ", m.id,
                  std::string(model_name(m.model)).c_str(), m.master_id);
    out += buf;
  }
  return out;
}

}  // namespace egomi::can::dm
