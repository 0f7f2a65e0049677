// The simulator's motor lists: parsed from a `--motors` string, or a named robot preset.
//
//   spec    := entry ("," entry)*
//   entry   := ID ":" MODEL [":" MASTER_ID]     ids decimal or 0x-hex, MODEL as in dm_protocol
//   e.g. "1:DM4340,2:DM4340,3:DM4340,4:DM4310,5:DM4310,6:DM4310", "0x07:DM4310:0x27"
// The master id defaults to id + 0x10. Presets (PROTOCOLS.md §3):
//   yam          0x01-0x03 DM4340, 0x04-0x06 DM4310
//   yam_gripper  yam plus the gripper 0x07 DM4310
//   openarm      J1-J2 DM8009, J3-J4 DM4340, J5-J7 DM4310, gripper DM4310: ids 0x01-0x08
// Every other field of MotorConfig comes from `defaults`. Start-up only.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "services/dm/motor_config.hpp"

namespace egomi::can::dm {

class MotorSpecError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Throws MotorSpecError (what(): the entry, what is wrong) on a malformed list, an unknown
// model, an id outside 1-0x7FE or a duplicated id.
std::vector<MotorConfig> parse_motor_list(std::string_view spec, const MotorConfig& defaults = {});

// Throws MotorSpecError on an unknown preset name.
std::vector<MotorConfig> preset_motor_list(std::string_view preset, const MotorConfig& defaults = {});

// "0x01 DM4340 (master 0x11), ..." for logs and the ready line.
std::string describe_motor_list(const std::vector<MotorConfig>& motors);

}  // namespace egomi::can::dm
