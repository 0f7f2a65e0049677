// The Robotiq 2F-85 register map, pure (no I/O): the three command registers at 0x03E8 and
// the three status registers at 0x07D0, as named fields in vendor units (0..255), with the
// names of the status and fault codes. Conversion to and from SI and normalised units is
// Calibration's job; nothing outside the protocol layer sees these raw values.
//
// Register bytes (each register big-endian: byte 0 is the high byte of register 0):
//
// | byte | command (0x03E8..0x03EA)                   | status (0x07D0..0x07D2)                     |
// |------|--------------------------------------------|---------------------------------------------|
// | 0    | rACT bit0, rGTO bit3, rATR bit4, rARD bit5 | gACT bit0, gGTO bit3, gSTA bits4-5, gOBJ 6-7 |
// | 1    | reserved                                   | reserved                                    |
// | 2    | reserved                                   | gFLT low nibble, kFLT high nibble           |
// | 3    | rPR requested position (0 open..255 closed)| gPR echo of rPR                             |
// | 4    | rSP speed                                  | gPO measured position                       |
// | 5    | rFR force                                  | gCU current, about 10 mA per count          |
//
// Threading: plain values.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace egomi::gripper {

inline constexpr uint16_t kCommandAddress = 0x03E8;
inline constexpr uint16_t kStatusAddress = 0x07D0;
inline constexpr uint16_t kRegisterCount = 3;

using Registers = std::array<uint16_t, kRegisterCount>;

struct CommandRegisters {
  bool rACT = false;   // activate
  bool rGTO = false;   // go to the requested position
  bool rATR = false;   // automatic release
  bool rARD = false;   // automatic release direction (1 open)
  uint8_t rPR = 0;
  uint8_t rSP = 0;
  uint8_t rFR = 0;

  Registers to_registers() const;
  static CommandRegisters from_registers(const Registers& r);
  bool operator==(const CommandRegisters&) const = default;

  static CommandRegisters reset() { return {}; }
  static CommandRegisters activate() {
    CommandRegisters c;
    c.rACT = true;
    return c;
  }
  static CommandRegisters go_to(uint8_t position, uint8_t speed, uint8_t force) {
    CommandRegisters c;
    c.rACT = true;
    c.rGTO = true;
    c.rPR = position;
    c.rSP = speed;
    c.rFR = force;
    return c;
  }
};

// gSTA.
enum class ActivationStatus : uint8_t { kReset = 0, kActivating = 1, kUnused = 2, kActivated = 3 };
// gOBJ.
enum class ObjectStatus : uint8_t {
  kMoving = 0,
  kContactOpening = 1,
  kContactClosing = 2,
  kAtPosition = 3
};

struct StatusRegisters {
  bool gACT = false;
  bool gGTO = false;
  ActivationStatus gSTA = ActivationStatus::kReset;
  ObjectStatus gOBJ = ObjectStatus::kMoving;
  uint8_t gFLT = 0;
  uint8_t kFLT = 0;
  uint8_t gPR = 0;
  uint8_t gPO = 0;
  uint8_t gCU = 0;

  Registers to_registers() const;
  // From the three registers; `count` < 3 leaves the missing fields zero (the activation
  // poll of the manual reads register 0 only).
  static StatusRegisters from_registers(const uint16_t* regs, int count);
  bool operator==(const StatusRegisters&) const = default;

  bool activated() const { return gSTA == ActivationStatus::kActivated; }
};

// gFLT codes (manual): 0x05 and 0x07 priority faults, 0x08 and 0x09 minor faults, 0x0A-0x0F
// major faults, which clear only with rACT 0 then 1.
inline constexpr uint8_t kFaultNone = 0x00;
inline constexpr uint8_t kFaultActionDelayed = 0x05;
inline constexpr uint8_t kFaultActivationBitNotSet = 0x07;
inline constexpr uint8_t kFaultOverTemperature = 0x08;
inline constexpr uint8_t kFaultNoCommunication = 0x09;
inline constexpr uint8_t kFaultUndervoltage = 0x0A;
inline constexpr uint8_t kFaultAutoReleaseInProgress = 0x0B;
inline constexpr uint8_t kFaultInternal = 0x0C;
inline constexpr uint8_t kFaultActivation = 0x0D;
inline constexpr uint8_t kFaultOvercurrent = 0x0E;
inline constexpr uint8_t kFaultAutoReleaseComplete = 0x0F;

// Short snake_case name of a gFLT code: "" for none, "unknown" for a code the manual does
// not list.
std::string_view fault_name(uint8_t gflt);
bool is_major_fault(uint8_t gflt);
std::string_view activation_name(ActivationStatus s);
std::string_view object_name(ObjectStatus s);

}  // namespace egomi::gripper
