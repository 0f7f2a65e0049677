// libmodbus RTU master (see rtu_master.hpp).
#include "gripper_driver/rtu_master.hpp"

#include <modbus/modbus.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <utility>

namespace egomi::gripper {

const char* outcome_name(BusOutcome outcome) {
  switch (outcome) {
    case BusOutcome::kOk: return "ok";
    case BusOutcome::kTimeout: return "timeout";
    case BusOutcome::kBadCrc: return "bad_crc";
    case BusOutcome::kWrongSlave: return "wrong_slave";
    case BusOutcome::kException: return "modbus_exception";
    case BusOutcome::kBadReply: return "bad_reply";
    case BusOutcome::kDeviceLost: return "device_lost";
  }
  return "unknown";
}

RtuMaster::~RtuMaster() { close(); }

RtuMaster::RtuMaster(RtuMaster&& other) noexcept
    : ctx_(std::exchange(other.ctx_, nullptr)), error_(std::move(other.error_)) {}

RtuMaster& RtuMaster::operator=(RtuMaster&& other) noexcept {
  if (this != &other) {
    close();
    ctx_ = std::exchange(other.ctx_, nullptr);
    error_ = std::move(other.error_);
  }
  return *this;
}

bool RtuMaster::open(const SerialOptions& o) {
  close();
  ctx_ = modbus_new_rtu(o.device.c_str(), o.baud, o.parity, o.data_bits, o.stop_bits);
  if (ctx_ == nullptr) {
    error_ = "modbus_new_rtu " + o.device + ": " + std::strerror(errno);
    return false;
  }
  const auto timeout_us = static_cast<long>(std::lround(o.response_timeout_s * 1e6));
  if (modbus_set_slave(ctx_, o.slave) != 0 ||
      modbus_set_response_timeout(ctx_, static_cast<uint32_t>(timeout_us / 1000000),
                                  static_cast<uint32_t>(timeout_us % 1000000)) != 0 ||
      modbus_set_error_recovery(ctx_, MODBUS_ERROR_RECOVERY_NONE) != 0) {
    error_ = std::string("modbus set-up: ") + modbus_strerror(errno);
    close();
    return false;
  }
  if (modbus_connect(ctx_) != 0) {
    error_ = "open " + o.device + ": " + modbus_strerror(errno);
    close();
    return false;
  }
  modbus_flush(ctx_);
  error_.clear();
  return true;
}

void RtuMaster::close() {
  if (ctx_ == nullptr) return;
  modbus_close(ctx_);
  modbus_free(ctx_);
  ctx_ = nullptr;
}

BusOutcome RtuMaster::outcome_of(int rc, int expected) {
  if (rc == expected) return BusOutcome::kOk;
  const int err = errno;
  error_ = modbus_strerror(err);
  BusOutcome outcome = BusOutcome::kBadReply;
  if (rc >= 0) {
    outcome = BusOutcome::kBadReply;
  } else if (err == ETIMEDOUT) {
    outcome = BusOutcome::kTimeout;
  } else if (err == EMBBADCRC) {
    outcome = BusOutcome::kBadCrc;
  } else if (err == EMBBADSLAVE) {
    outcome = BusOutcome::kWrongSlave;
  } else if (err > MODBUS_ENOBASE && err <= EMBXGTAR) {
    outcome = BusOutcome::kException;
  } else if (err == EIO || err == ENXIO || err == ENODEV || err == EBADF || err == ECONNRESET ||
             err == EPIPE) {
    outcome = BusOutcome::kDeviceLost;
  }
  // Whatever is left of a bad or foreign reply would be read as the next one.
  if (outcome != BusOutcome::kDeviceLost) modbus_flush(ctx_);
  return outcome;
}

BusOutcome RtuMaster::write_registers(uint16_t address, int count, const uint16_t* values) {
  if (ctx_ == nullptr) return BusOutcome::kDeviceLost;
  return outcome_of(modbus_write_registers(ctx_, address, count, values), count);
}

BusOutcome RtuMaster::read_input_registers(uint16_t address, int count, uint16_t* out) {
  if (ctx_ == nullptr) return BusOutcome::kDeviceLost;
  return outcome_of(modbus_read_input_registers(ctx_, address, count, out), count);
}

BusOutcome RtuMaster::write_and_read_registers(uint16_t write_address, int write_count,
                                               const uint16_t* values, uint16_t read_address,
                                               int read_count, uint16_t* out) {
  if (ctx_ == nullptr) return BusOutcome::kDeviceLost;
  return outcome_of(modbus_write_and_read_registers(ctx_, write_address, write_count, values,
                                                    read_address, read_count, out),
                    read_count);
}

}  // namespace egomi::gripper
