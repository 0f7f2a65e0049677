// Pure encode and decode of Damiao (DM) motor frames: MIT commands, the special frames
// (enable, disable, set zero, clear error), feedback, and register access through id 0x7FF.
// No I/O; every function is golden-byte tested (tests/unit/dm/dm_protocol_test.cpp).
// Facts and formulas: ../shared/reference/PROTOCOLS.md §3.
//
// MIT command frame (to id = motor id + 0x000), 8 bytes, fixed point over each range:
//   D0 p[15:8]  D1 p[7:0]  D2 v[11:4]  D3 v[3:0]|kp[11:8]  D4 kp[7:0]
//   D5 kd[11:4] D6 kd[3:0]|t[11:8]     D7 t[7:0]
// Feedback frame (on the master id), 8 bytes:
//   D0 state[3:0]<<4 | motor id[3:0]  D1-D2 p (16)  D3 v[11:4]  D4 v[3:0]|t[11:8]  D5 t[7:0]
//   D6 MOSFET °C  D7 rotor °C
// Feedback is matched to a motor by its CAN id, never by the D0 nibble.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

namespace egomi::can::dm {

using Payload = std::array<uint8_t, 8>;

// Scaling ranges of one motor: position in [-pmax, pmax] rad, velocity in [-vmax, vmax] rad/s,
// torque in [-tmax, tmax] N·m. Read from registers 21-23 at start; the model table is only
// the fallback the simulator uses and the check the driver logs against.
struct MotorLimits {
  double pmax_rad = 12.5;
  double vmax_rad_s = 30.0;
  double tmax_Nm = 10.0;
};

enum class MotorModel { kDM4310, kDM4340, kDM3507, kDM8009, kDM6248 };

MotorLimits model_limits(MotorModel model);
std::string_view model_name(MotorModel model);          // "DM4310"
std::optional<MotorModel> parse_model(std::string_view name);  // "DM4310" -> kDM4310

inline constexpr double kKpMax_Nm_per_rad = 500.0;
inline constexpr double kKdMax_Nm_s_per_rad = 5.0;

// Fixed point of PROTOCOLS §3: u = trunc((clamp(x) - min) * (2^bits - 1) / (max - min)).
// NaN encodes as min (callers reject NaN before encoding).
uint32_t float_to_uint(double x, double min, double max, int bits);
double uint_to_float(uint32_t u, double min, double max, int bits);

// Command ids: motor id + mode offset.
enum class ControlMode : uint32_t { kMit = 1, kPositionVelocity = 2, kVelocity = 3, kPositionForce = 4 };
inline constexpr uint32_t kMitIdOffset = 0x000;
inline constexpr uint32_t kPositionVelocityIdOffset = 0x100;
inline constexpr uint32_t kVelocityIdOffset = 0x200;
inline constexpr uint32_t kPositionForceIdOffset = 0x300;
inline constexpr uint32_t kRegisterId = 0x7FF;

struct MitCommand {
  double position_rad = 0.0;
  double velocity_rad_s = 0.0;
  double kp_Nm_per_rad = 0.0;
  double kd_Nm_s_per_rad = 0.0;
  double torque_Nm = 0.0;
};

// Values outside their range are clamped (kp to [0, 500], kd to [0, 5]).
Payload encode_mit(const MitCommand& command, const MotorLimits& limits);
MitCommand decode_mit(std::span<const uint8_t, 8> data, const MotorLimits& limits);

// Damping with the given kd: kp = 0, zero velocity and torque. What the chain sends on every
// fault and on e-stop.
MitCommand damping_command(double kd_Nm_s_per_rad);

// Special frames: seven 0xFF then the code, sent on the MIT command id.
enum class Special : uint8_t { kEnable = 0xFC, kDisable = 0xFD, kSetZero = 0xFE, kClearError = 0xFB };
Payload encode_special(Special special);
std::optional<Special> decode_special(std::span<const uint8_t> data);  // nullopt: not a special frame
std::string_view special_name(Special special);

// Motor state codes, the high nibble of feedback D0.
enum class MotorState : uint8_t {
  kDisabled = 0x0,
  kEnabled = 0x1,
  kOverVoltage = 0x8,
  kUnderVoltage = 0x9,
  kOverCurrent = 0xA,
  kMosfetOverTemperature = 0xB,
  kCoilOverTemperature = 0xC,
  kLostCommunication = 0xD,
  kOverload = 0xE,
};
// "disabled", "enabled", "overvoltage", ..., "unknown_0x5" for codes the manual does not name.
std::string_view state_name(uint8_t code);
// True for every code but disabled and enabled (unknown codes count as faults).
bool is_fault(uint8_t code);

struct Feedback {
  uint8_t state = 0;          // MotorState code (4 bits)
  uint8_t id_nibble = 0;      // low nibble of D0: logged, never used to match
  double position_rad = 0.0;
  double velocity_rad_s = 0.0;
  double torque_Nm = 0.0;
  double temp_mosfet_C = 0.0;  // whole degrees on the wire, 0..255
  double temp_rotor_C = 0.0;
};

Feedback decode_feedback(std::span<const uint8_t, 8> data, const MotorLimits& limits);
Payload encode_feedback(const Feedback& feedback, const MotorLimits& limits);  // the simulator's side

// Registers (RID) the stack uses; 7-10 are uint32, 21-23 float32, both little-endian in D4-D7.
enum class Register : uint8_t {
  kMstId = 7,      // master (feedback) id
  kEscId = 8,      // the motor's own id
  kTimeout = 9,    // command timeout in units of 50 µs; the motor damps itself after it
  kCtrlMode = 10,  // ControlMode
  kPmax = 21,
  kVmax = 22,
  kTmax = 23,
};
bool register_is_float(uint8_t rid);
std::string_view register_name(uint8_t rid);  // "PMAX", "unknown_42"
inline constexpr double kTimeoutRegisterUnit_s = 50e-6;

enum class RegisterOp : uint8_t { kRead = 0x33, kWrite = 0x55, kSave = 0xAA, kRefresh = 0xCC };

// A request to id 0x7FF: [idL, idH, op, rid, value LE]; a reply on the master id echoes
// D0-D3 and carries the value in D4-D7.
struct RegisterMessage {
  uint16_t motor_id = 0;
  RegisterOp op = RegisterOp::kRead;
  uint8_t rid = 0;
  uint32_t raw = 0;  // the value's bits (a float's bit pattern for float registers)
};

Payload encode_register(const RegisterMessage& message);  // request and reply share the layout
// nullopt when D2 is not a register op.
std::optional<RegisterMessage> decode_register(std::span<const uint8_t> data);
// True when a frame on motor_id's master id is the reply to `request`: D0-D3 echo it.
bool is_register_reply(std::span<const uint8_t> data, const RegisterMessage& request);

uint32_t float_bits(float value);
float bits_float(uint32_t raw);

}  // namespace egomi::can::dm
