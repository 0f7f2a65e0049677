// Robotiq 2F-85 register packing and status names (see robotiq_registers.hpp).
#include "gripper_driver/robotiq_registers.hpp"

namespace egomi::gripper {
namespace {

uint16_t word(uint8_t hi, uint8_t lo) { return static_cast<uint16_t>((hi << 8) | lo); }
uint8_t hi(uint16_t w) { return static_cast<uint8_t>(w >> 8); }
uint8_t lo(uint16_t w) { return static_cast<uint8_t>(w & 0xFF); }

}  // namespace

Registers CommandRegisters::to_registers() const {
  const uint8_t action = static_cast<uint8_t>((rACT ? 0x01 : 0) | (rGTO ? 0x08 : 0) |
                                              (rATR ? 0x10 : 0) | (rARD ? 0x20 : 0));
  return {word(action, 0), word(0, rPR), word(rSP, rFR)};
}

CommandRegisters CommandRegisters::from_registers(const Registers& r) {
  CommandRegisters c;
  const uint8_t action = hi(r[0]);
  c.rACT = (action & 0x01) != 0;
  c.rGTO = (action & 0x08) != 0;
  c.rATR = (action & 0x10) != 0;
  c.rARD = (action & 0x20) != 0;
  c.rPR = lo(r[1]);
  c.rSP = hi(r[2]);
  c.rFR = lo(r[2]);
  return c;
}

Registers StatusRegisters::to_registers() const {
  const uint8_t b0 = static_cast<uint8_t>((gACT ? 0x01 : 0) | (gGTO ? 0x08 : 0) |
                                          (static_cast<uint8_t>(gSTA) << 4) |
                                          (static_cast<uint8_t>(gOBJ) << 6));
  const uint8_t b2 = static_cast<uint8_t>((kFLT << 4) | (gFLT & 0x0F));
  return {word(b0, 0), word(b2, gPR), word(gPO, gCU)};
}

StatusRegisters StatusRegisters::from_registers(const uint16_t* regs, int count) {
  StatusRegisters s;
  if (count >= 1) {
    const uint8_t b0 = hi(regs[0]);
    s.gACT = (b0 & 0x01) != 0;
    s.gGTO = (b0 & 0x08) != 0;
    s.gSTA = static_cast<ActivationStatus>((b0 >> 4) & 0x03);
    s.gOBJ = static_cast<ObjectStatus>((b0 >> 6) & 0x03);
  }
  if (count >= 2) {
    s.gFLT = hi(regs[1]) & 0x0F;
    s.kFLT = static_cast<uint8_t>(hi(regs[1]) >> 4);
    s.gPR = lo(regs[1]);
  }
  if (count >= 3) {
    s.gPO = hi(regs[2]);
    s.gCU = lo(regs[2]);
  }
  return s;
}

std::string_view fault_name(uint8_t gflt) {
  switch (gflt) {
    case kFaultNone: return "";
    case kFaultActionDelayed: return "action_delayed";
    case kFaultActivationBitNotSet: return "activation_bit_not_set";
    case kFaultOverTemperature: return "over_temperature";
    case kFaultNoCommunication: return "no_communication";
    case kFaultUndervoltage: return "undervoltage";
    case kFaultAutoReleaseInProgress: return "auto_release_in_progress";
    case kFaultInternal: return "internal_fault";
    case kFaultActivation: return "activation_fault";
    case kFaultOvercurrent: return "overcurrent";
    case kFaultAutoReleaseComplete: return "auto_release_complete";
    default: return "unknown";
  }
}

bool is_major_fault(uint8_t gflt) { return gflt >= kFaultUndervoltage && gflt <= kFaultAutoReleaseComplete; }

std::string_view activation_name(ActivationStatus s) {
  switch (s) {
    case ActivationStatus::kReset: return "reset";
    case ActivationStatus::kActivating: return "activating";
    case ActivationStatus::kUnused: return "unused";
    case ActivationStatus::kActivated: return "activated";
  }
  return "unknown";
}

std::string_view object_name(ObjectStatus s) {
  switch (s) {
    case ObjectStatus::kMoving: return "moving";
    case ObjectStatus::kContactOpening: return "contact_opening";
    case ObjectStatus::kContactClosing: return "contact_closing";
    case ObjectStatus::kAtPosition: return "at_position";
  }
  return "unknown";
}

}  // namespace egomi::gripper
