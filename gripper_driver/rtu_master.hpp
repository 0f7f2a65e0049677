// The thin transport: a libmodbus RTU master on one serial device, owning its modbus_t
// (move-only; a moved-from master owns nothing). It only moves registers; what they mean
// is robotiq_registers' business. Every call returns an outcome instead of throwing, so the
// control loop counts bus errors by reason and carries on.
//
// Threading: one thread (the driver's loop) at a time.
#pragma once

#include <cstdint>
#include <string>

struct _modbus;

namespace egomi::gripper {

struct SerialOptions {
  std::string device = "/dev/ttyUSB0";
  int baud = 115200;
  char parity = 'N';
  int data_bits = 8;
  int stop_bits = 1;
  uint8_t slave = 9;
  double response_timeout_s = 0.02;
};

enum class BusOutcome {
  kOk,
  kTimeout,         // no (complete) reply in time: a silent frame
  kBadCrc,          // reply with a wrong CRC, ignored
  kWrongSlave,      // reply from another slave id, ignored
  kException,       // a Modbus exception reply
  kBadReply,        // malformed or unexpected reply
  kDeviceLost,      // the device went away (EIO, ENXIO, ...): close and reopen
};

// Counter name of an outcome ("timeout", "bad_crc", ...).
const char* outcome_name(BusOutcome outcome);

class RtuMaster {
 public:
  RtuMaster() = default;
  ~RtuMaster();
  RtuMaster(RtuMaster&& other) noexcept;
  RtuMaster& operator=(RtuMaster&& other) noexcept;
  RtuMaster(const RtuMaster&) = delete;
  RtuMaster& operator=(const RtuMaster&) = delete;

  // Opens and configures the device; false with error() set (errno text) on failure.
  bool open(const SerialOptions& options);
  void close();
  bool is_open() const { return ctx_ != nullptr; }
  const std::string& error() const { return error_; }

  BusOutcome write_registers(uint16_t address, int count, const uint16_t* values);
  BusOutcome read_input_registers(uint16_t address, int count, uint16_t* out);
  BusOutcome write_and_read_registers(uint16_t write_address, int write_count,
                                      const uint16_t* values, uint16_t read_address,
                                      int read_count, uint16_t* out);

 private:
  BusOutcome outcome_of(int rc, int expected);

  _modbus* ctx_ = nullptr;
  std::string error_;
};

}  // namespace egomi::gripper
