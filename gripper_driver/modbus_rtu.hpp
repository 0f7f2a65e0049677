// Modbus RTU framing, pure (no I/O): CRC-16/MODBUS and the request/reply frames the
// Robotiq 2F-85 uses (FC04 read input registers, FC16 write multiple registers, FC23
// read/write multiple registers). The driver's wire traffic goes through libmodbus; these
// functions are what the golden-byte tests compare it with and what the simulator (an RTU
// slave) parses and answers with.
//
// Frame layout (all multi-byte fields big-endian except the CRC, which is low byte first):
//
// | frame          | bytes                                                                  |
// |----------------|------------------------------------------------------------------------|
// | FC04 request   | slave 04 addr_hi addr_lo n_hi n_lo crc_lo crc_hi                        |
// | FC04 reply     | slave 04 2n data[2n] crc                                                |
// | FC16 request   | slave 10 addr(2) n(2) 2n data[2n] crc                                   |
// | FC16 reply     | slave 10 addr(2) n(2) crc                                               |
// | FC23 request   | slave 17 read_addr(2) read_n(2) write_addr(2) write_n(2) 2w data crc     |
// | FC23 reply     | slave 17 2r data[2r] crc                                                |
//
// Threading: every function is pure and reentrant.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace egomi::gripper {

using Bytes = std::vector<uint8_t>;

inline constexpr uint8_t kFcReadHolding = 0x03;
inline constexpr uint8_t kFcReadInput = 0x04;
inline constexpr uint8_t kFcWriteMultiple = 0x10;
inline constexpr uint8_t kFcReadWrite = 0x17;

// CRC-16/MODBUS (poly 0xA001 reflected, init 0xFFFF) of `data`.
uint16_t crc16_modbus(std::span<const uint8_t> data);

// Appends the CRC, low byte first.
void append_crc(Bytes& frame);

// True when the last two bytes are the CRC of the rest.
bool crc_ok(std::span<const uint8_t> frame);

Bytes read_input_registers_request(uint8_t slave, uint16_t address, uint16_t count);
Bytes write_registers_request(uint8_t slave, uint16_t address, std::span<const uint16_t> values);
Bytes read_write_registers_request(uint8_t slave, uint16_t read_address, uint16_t read_count,
                                   uint16_t write_address, std::span<const uint16_t> values);

Bytes read_registers_reply(uint8_t slave, uint8_t function, std::span<const uint16_t> values);
Bytes write_registers_reply(uint8_t slave, uint16_t address, uint16_t count);
Bytes exception_reply(uint8_t slave, uint8_t function, uint8_t code);

// A request as the slave sees it.
struct RtuRequest {
  uint8_t slave = 0;
  uint8_t function = 0;
  uint16_t read_address = 0;    // FC03/04/23
  uint16_t read_count = 0;
  uint16_t write_address = 0;   // FC16/23
  std::vector<uint16_t> write_values;
};

enum class ParseStatus { kIncomplete, kOk, kBadCrc, kUnsupported };

struct ParseResult {
  ParseStatus status = ParseStatus::kIncomplete;
  std::size_t length = 0;   // bytes of the frame (kOk, kBadCrc); 0 when incomplete
  RtuRequest request;       // valid for kOk
};

// Parses the request at the front of `buffer` (a slave's receive buffer). The frame length
// follows from the function code; kUnsupported means the function code is unknown and the
// buffer cannot be framed (the caller drops it and waits for the line to go quiet).
ParseResult parse_request(std::span<const uint8_t> buffer);

// Number of bytes of the reply to `request` (for timing a 115200-baud line).
std::size_t reply_length(const RtuRequest& request);

// "09 10 03 E8" form, for test messages and logs.
std::string to_hex(std::span<const uint8_t> bytes);

}  // namespace egomi::gripper
