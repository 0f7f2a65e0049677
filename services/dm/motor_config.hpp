// What one simulated Damiao motor is (its ids, model, registers at power-up and physics), and
// the snapshot of its state the simulator reports (status command, tests, the lead's
// fault-injection tests). Plain data, no behaviour.
#pragma once

#include <cstdint>

#include "services/dm/dm_protocol.hpp"

namespace egomi::can::dm {

// The load the motor drives and how it heats up. Defaults are a small arm link: enough for
// PD tracking to look like a real joint (overdamped with the I2RT gains), not a calibration.
struct MotorPhysics {
  double inertia_kg_m2 = 0.0;             // 0: 0.002 kg·m² per N·m of the model's TMAX
  double friction_Nm_s_per_rad = 0.05;    // viscous friction
  double coulomb_friction_Nm = 0.05;      // dry friction; a joint at rest needs more torque to move
  double damping_kd_Nm_s_per_rad = 1.0;   // what the motor applies itself in damping
  double step_s = 100e-6;                 // fixed integration step (shortened if unstable)
  double ambient_C = 25.0;
  double mosfet_C_per_Nm = 1.0;           // steady-state temperature rise per |τ|
  double rotor_C_per_Nm = 2.0;
  double mosfet_time_constant_s = 30.0;
  double rotor_time_constant_s = 120.0;
};

struct MotorConfig {
  uint16_t id = 1;                        // ESC_ID: commands on id + mode offset
  uint16_t master_id = 0x11;              // MST_ID: feedback and register replies
  MotorModel model = MotorModel::kDM4310;
  ControlMode ctrl_mode = ControlMode::kMit;  // CTRL_MODE at power-up
  uint32_t timeout_register = 0;          // TIMEOUT at power-up, units of 50 µs; 0 = off
  double initial_position_rad = 0.0;
  MotorPhysics physics;
};

struct MotorCounters {
  uint64_t frames = 0;              // frames addressed to the motor
  uint64_t mit_applied = 0;         // MIT frames that set the command
  uint64_t mit_ignored_mode = 0;    // MIT frames while CTRL_MODE is not MIT (answered, not applied)
  uint64_t mit_ignored_state = 0;   // MIT frames while disabled or faulted (answered, not applied)
  uint64_t other_mode_frames = 0;   // frames on the id + 0x100/0x200/0x300 of the current mode
  uint64_t specials = 0;
  uint64_t register_requests = 0;
  uint64_t unknown_registers = 0;   // reads or writes of a RID the simulator has not (no reply)
  uint64_t rejected_writes = 0;     // writes of an invalid value (reply carries the old value)
  uint64_t malformed = 0;           // addressed frames of the wrong length (no reply)
  uint64_t timeouts = 0;            // TIMEOUT expiries (lost communication)
};

struct MotorStatus {
  uint16_t id = 0;
  uint16_t master_id = 0;
  MotorModel model = MotorModel::kDM4310;
  uint8_t state = 0;                // MotorState code
  ControlMode ctrl_mode = ControlMode::kMit;
  uint32_t timeout_register = 0;
  MotorLimits limits;               // PMAX/VMAX/TMAX registers
  bool damping = false;             // the motor damps itself (lost communication)
  double position_rad = 0.0;
  double velocity_rad_s = 0.0;
  double torque_Nm = 0.0;           // applied
  double temp_mosfet_C = 0.0;
  double temp_rotor_C = 0.0;
  MitCommand command;               // the command in force
  int64_t last_command_ns = 0;      // CLOCK_MONOTONIC of the last command frame
  MotorCounters counters;
  uint64_t replies = 0;             // filled by MotorBank
  uint64_t replies_dropped = 0;     // filled by MotorBank
};

}  // namespace egomi::can::dm
