// Implementation of the Damiao (DM) frame codec: fixed point, MIT, special, feedback and
// register frames (PROTOCOLS.md §3). Pure functions, no I/O, no allocation after start-up.
#include "services/dm/dm_protocol.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <string>

namespace egomi::can::dm {

namespace {

struct ModelRow {
  MotorModel model;
  std::string_view name;
  MotorLimits limits;
};

constexpr std::array<ModelRow, 5> kModels{{
    {MotorModel::kDM4310, "DM4310", {12.5, 30.0, 10.0}},
    {MotorModel::kDM4340, "DM4340", {12.5, 10.0, 28.0}},
    {MotorModel::kDM3507, "DM3507", {12.5, 50.0, 5.0}},
    {MotorModel::kDM8009, "DM8009", {12.5, 45.0, 54.0}},
    {MotorModel::kDM6248, "DM6248", {12.5, 20.0, 120.0}},
}};

const ModelRow& model_row(MotorModel model) {
  for (const auto& row : kModels) {
    if (row.model == model) return row;
  }
  return kModels[0];
}

// "unknown_0x5" / "unknown_42" names, built once (thread-safe static initialisation).
const std::array<std::string, 256>& unknown_state_names() {
  static const std::array<std::string, 256> names = [] {
    std::array<std::string, 256> n;
    char buf[32];
    for (int i = 0; i < 256; ++i) {
      std::snprintf(buf, sizeof buf, "unknown_0x%X", i);
      n[static_cast<std::size_t>(i)] = buf;
    }
    return n;
  }();
  return names;
}

const std::array<std::string, 256>& unknown_register_names() {
  static const std::array<std::string, 256> names = [] {
    std::array<std::string, 256> n;
    for (int i = 0; i < 256; ++i) n[static_cast<std::size_t>(i)] = "unknown_" + std::to_string(i);
    return n;
  }();
  return names;
}

uint32_t max_code(int bits) {
  return bits >= 32 ? 0xFFFFFFFFu : (uint32_t{1} << bits) - 1u;
}

bool valid_range(double min, double max, int bits) {
  return bits >= 1 && bits <= 32 && std::isfinite(min) && std::isfinite(max) && max > min;
}

void put_le32(Payload& p, uint32_t v) {
  for (std::size_t i = 0; i < 4; ++i) p[4 + i] = static_cast<uint8_t>(v >> (8 * i));
}

uint8_t temp_byte(double temp_C) {
  if (!std::isfinite(temp_C)) return 0;
  return static_cast<uint8_t>(std::lround(std::clamp(temp_C, 0.0, 255.0)));
}

}  // namespace

MotorLimits model_limits(MotorModel model) { return model_row(model).limits; }

std::string_view model_name(MotorModel model) { return model_row(model).name; }

std::optional<MotorModel> parse_model(std::string_view name) {
  for (const auto& row : kModels) {
    if (row.name.size() != name.size()) continue;
    bool same = true;
    for (std::size_t i = 0; i < name.size(); ++i) {
      const char a = static_cast<char>(std::toupper(static_cast<unsigned char>(name[i])));
      if (a != row.name[i]) {
        same = false;
        break;
      }
    }
    if (same) return row.model;
  }
  return std::nullopt;
}

uint32_t float_to_uint(double x, double min, double max, int bits) {
  if (!valid_range(min, max, bits) || std::isnan(x)) return 0;
  const double clamped = std::clamp(x, min, max);
  const double scaled = (clamped - min) * static_cast<double>(max_code(bits)) / (max - min);
  // scaled is within [0, 2^bits - 1]; the min() guards the last ulp of the product.
  return std::min(static_cast<uint32_t>(std::trunc(scaled)), max_code(bits));
}

double uint_to_float(uint32_t u, double min, double max, int bits) {
  if (!valid_range(min, max, bits)) return std::isfinite(min) ? min : 0.0;
  const uint32_t code = u & max_code(bits);
  return static_cast<double>(code) * (max - min) / static_cast<double>(max_code(bits)) + min;
}

Payload encode_mit(const MitCommand& command, const MotorLimits& limits) {
  const uint32_t p = float_to_uint(command.position_rad, -limits.pmax_rad, limits.pmax_rad, 16);
  const uint32_t v = float_to_uint(command.velocity_rad_s, -limits.vmax_rad_s, limits.vmax_rad_s, 12);
  const uint32_t kp = float_to_uint(command.kp_Nm_per_rad, 0.0, kKpMax_Nm_per_rad, 12);
  const uint32_t kd = float_to_uint(command.kd_Nm_s_per_rad, 0.0, kKdMax_Nm_s_per_rad, 12);
  const uint32_t t = float_to_uint(command.torque_Nm, -limits.tmax_Nm, limits.tmax_Nm, 12);
  return Payload{
      static_cast<uint8_t>(p >> 8),
      static_cast<uint8_t>(p & 0xFF),
      static_cast<uint8_t>(v >> 4),
      static_cast<uint8_t>(((v & 0xF) << 4) | (kp >> 8)),
      static_cast<uint8_t>(kp & 0xFF),
      static_cast<uint8_t>(kd >> 4),
      static_cast<uint8_t>(((kd & 0xF) << 4) | (t >> 8)),
      static_cast<uint8_t>(t & 0xFF),
  };
}

MitCommand decode_mit(std::span<const uint8_t, 8> d, const MotorLimits& limits) {
  const uint32_t p = (uint32_t{d[0]} << 8) | d[1];
  const uint32_t v = (uint32_t{d[2]} << 4) | (d[3] >> 4);
  const uint32_t kp = ((uint32_t{d[3]} & 0xF) << 8) | d[4];
  const uint32_t kd = (uint32_t{d[5]} << 4) | (d[6] >> 4);
  const uint32_t t = ((uint32_t{d[6]} & 0xF) << 8) | d[7];
  MitCommand c;
  c.position_rad = uint_to_float(p, -limits.pmax_rad, limits.pmax_rad, 16);
  c.velocity_rad_s = uint_to_float(v, -limits.vmax_rad_s, limits.vmax_rad_s, 12);
  c.kp_Nm_per_rad = uint_to_float(kp, 0.0, kKpMax_Nm_per_rad, 12);
  c.kd_Nm_s_per_rad = uint_to_float(kd, 0.0, kKdMax_Nm_s_per_rad, 12);
  c.torque_Nm = uint_to_float(t, -limits.tmax_Nm, limits.tmax_Nm, 12);
  return c;
}

MitCommand damping_command(double kd_Nm_s_per_rad) {
  MitCommand c;
  c.kd_Nm_s_per_rad = kd_Nm_s_per_rad;
  return c;
}

Payload encode_special(Special special) {
  Payload p;
  p.fill(0xFF);
  p[7] = static_cast<uint8_t>(special);
  return p;
}

std::optional<Special> decode_special(std::span<const uint8_t> data) {
  if (data.size() != 8) return std::nullopt;
  for (std::size_t i = 0; i < 7; ++i) {
    if (data[i] != 0xFF) return std::nullopt;
  }
  switch (data[7]) {
    case 0xFC: return Special::kEnable;
    case 0xFD: return Special::kDisable;
    case 0xFE: return Special::kSetZero;
    case 0xFB: return Special::kClearError;
    default: return std::nullopt;
  }
}

std::string_view special_name(Special special) {
  switch (special) {
    case Special::kEnable: return "enable";
    case Special::kDisable: return "disable";
    case Special::kSetZero: return "set_zero";
    case Special::kClearError: return "clear_error";
  }
  return "unknown";
}

std::string_view state_name(uint8_t code) {
  switch (code) {
    case 0x0: return "disabled";
    case 0x1: return "enabled";
    case 0x8: return "overvoltage";
    case 0x9: return "undervoltage";
    case 0xA: return "overcurrent";
    case 0xB: return "mosfet_overtemperature";
    case 0xC: return "coil_overtemperature";
    case 0xD: return "lost_communication";
    case 0xE: return "overload";
    default: return unknown_state_names()[code];
  }
}

bool is_fault(uint8_t code) { return code != 0x0 && code != 0x1; }

Feedback decode_feedback(std::span<const uint8_t, 8> d, const MotorLimits& limits) {
  Feedback f;
  f.state = static_cast<uint8_t>(d[0] >> 4);
  f.id_nibble = static_cast<uint8_t>(d[0] & 0xF);
  const uint32_t p = (uint32_t{d[1]} << 8) | d[2];
  const uint32_t v = (uint32_t{d[3]} << 4) | (d[4] >> 4);
  const uint32_t t = ((uint32_t{d[4]} & 0xF) << 8) | d[5];
  f.position_rad = uint_to_float(p, -limits.pmax_rad, limits.pmax_rad, 16);
  f.velocity_rad_s = uint_to_float(v, -limits.vmax_rad_s, limits.vmax_rad_s, 12);
  f.torque_Nm = uint_to_float(t, -limits.tmax_Nm, limits.tmax_Nm, 12);
  f.temp_mosfet_C = d[6];
  f.temp_rotor_C = d[7];
  return f;
}

Payload encode_feedback(const Feedback& f, const MotorLimits& limits) {
  const uint32_t p = float_to_uint(f.position_rad, -limits.pmax_rad, limits.pmax_rad, 16);
  const uint32_t v = float_to_uint(f.velocity_rad_s, -limits.vmax_rad_s, limits.vmax_rad_s, 12);
  const uint32_t t = float_to_uint(f.torque_Nm, -limits.tmax_Nm, limits.tmax_Nm, 12);
  return Payload{
      static_cast<uint8_t>(((f.state & 0xF) << 4) | (f.id_nibble & 0xF)),
      static_cast<uint8_t>(p >> 8),
      static_cast<uint8_t>(p & 0xFF),
      static_cast<uint8_t>(v >> 4),
      static_cast<uint8_t>(((v & 0xF) << 4) | (t >> 8)),
      static_cast<uint8_t>(t & 0xFF),
      temp_byte(f.temp_mosfet_C),
      temp_byte(f.temp_rotor_C),
  };
}

bool register_is_float(uint8_t rid) {
  // Damiao's register map: 0-6, 11-12, 17-34 and 80-81 hold floats; the ids, timeout, mode,
  // versions, serial, pole pairs and CAN bitrate (7-10, 13-16, 35-36) are integers. The
  // stack itself reads 7-10 and 21-23.
  return rid <= 6 || rid == 11 || rid == 12 || (rid >= 17 && rid <= 34) || rid == 80 || rid == 81;
}

std::string_view register_name(uint8_t rid) {
  switch (rid) {
    case 7: return "MST_ID";
    case 8: return "ESC_ID";
    case 9: return "TIMEOUT";
    case 10: return "CTRL_MODE";
    case 21: return "PMAX";
    case 22: return "VMAX";
    case 23: return "TMAX";
    default: return unknown_register_names()[rid];
  }
}

Payload encode_register(const RegisterMessage& message) {
  Payload p{};
  p[0] = static_cast<uint8_t>(message.motor_id & 0xFF);
  p[1] = static_cast<uint8_t>(message.motor_id >> 8);
  p[2] = static_cast<uint8_t>(message.op);
  p[3] = message.rid;
  put_le32(p, message.raw);
  return p;
}

std::optional<RegisterMessage> decode_register(std::span<const uint8_t> data) {
  if (data.size() < 4) return std::nullopt;
  RegisterMessage m;
  switch (data[2]) {
    case 0x33: m.op = RegisterOp::kRead; break;
    case 0x55: m.op = RegisterOp::kWrite; break;
    case 0xAA: m.op = RegisterOp::kSave; break;
    case 0xCC: m.op = RegisterOp::kRefresh; break;
    default: return std::nullopt;
  }
  m.motor_id = static_cast<uint16_t>(data[0] | (data[1] << 8));
  m.rid = data[3];
  for (std::size_t i = 4; i < std::min<std::size_t>(data.size(), 8); ++i) {
    m.raw |= uint32_t{data[i]} << (8 * (i - 4));
  }
  return m;
}

bool is_register_reply(std::span<const uint8_t> data, const RegisterMessage& request) {
  if (data.size() != 8) return false;
  const Payload head = encode_register(request);
  return std::equal(head.begin(), head.begin() + 4, data.begin());
}

uint32_t float_bits(float value) { return std::bit_cast<uint32_t>(value); }

float bits_float(uint32_t raw) { return std::bit_cast<float>(raw); }

}  // namespace egomi::can::dm
