// Modbus RTU frames and CRC-16/MODBUS (see modbus_rtu.hpp).
#include "gripper_driver/modbus_rtu.hpp"

#include <cstdio>

namespace egomi::gripper {
namespace {

void put16(Bytes& out, uint16_t v) {
  out.push_back(static_cast<uint8_t>(v >> 8));
  out.push_back(static_cast<uint8_t>(v & 0xFF));
}

uint16_t get16(std::span<const uint8_t> b, std::size_t at) {
  return static_cast<uint16_t>((b[at] << 8) | b[at + 1]);
}

void put_values(Bytes& out, std::span<const uint16_t> values) {
  for (const uint16_t v : values) put16(out, v);
}

}  // namespace

uint16_t crc16_modbus(std::span<const uint8_t> data) {
  uint16_t crc = 0xFFFF;
  for (const uint8_t byte : data) {
    crc = static_cast<uint16_t>(crc ^ byte);
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 1U) != 0 ? static_cast<uint16_t>((crc >> 1) ^ 0xA001) : static_cast<uint16_t>(crc >> 1);
    }
  }
  return crc;
}

void append_crc(Bytes& frame) {
  const uint16_t crc = crc16_modbus(frame);
  frame.push_back(static_cast<uint8_t>(crc & 0xFF));
  frame.push_back(static_cast<uint8_t>(crc >> 8));
}

bool crc_ok(std::span<const uint8_t> frame) {
  if (frame.size() < 4) return false;
  const uint16_t crc = crc16_modbus(frame.first(frame.size() - 2));
  return frame[frame.size() - 2] == (crc & 0xFF) && frame[frame.size() - 1] == (crc >> 8);
}

Bytes read_input_registers_request(uint8_t slave, uint16_t address, uint16_t count) {
  Bytes f{slave, kFcReadInput};
  put16(f, address);
  put16(f, count);
  append_crc(f);
  return f;
}

Bytes write_registers_request(uint8_t slave, uint16_t address, std::span<const uint16_t> values) {
  Bytes f{slave, kFcWriteMultiple};
  put16(f, address);
  put16(f, static_cast<uint16_t>(values.size()));
  f.push_back(static_cast<uint8_t>(2 * values.size()));
  put_values(f, values);
  append_crc(f);
  return f;
}

Bytes read_write_registers_request(uint8_t slave, uint16_t read_address, uint16_t read_count,
                                   uint16_t write_address, std::span<const uint16_t> values) {
  Bytes f{slave, kFcReadWrite};
  put16(f, read_address);
  put16(f, read_count);
  put16(f, write_address);
  put16(f, static_cast<uint16_t>(values.size()));
  f.push_back(static_cast<uint8_t>(2 * values.size()));
  put_values(f, values);
  append_crc(f);
  return f;
}

Bytes read_registers_reply(uint8_t slave, uint8_t function, std::span<const uint16_t> values) {
  Bytes f{slave, function, static_cast<uint8_t>(2 * values.size())};
  put_values(f, values);
  append_crc(f);
  return f;
}

Bytes write_registers_reply(uint8_t slave, uint16_t address, uint16_t count) {
  Bytes f{slave, kFcWriteMultiple};
  put16(f, address);
  put16(f, count);
  append_crc(f);
  return f;
}

Bytes exception_reply(uint8_t slave, uint8_t function, uint8_t code) {
  Bytes f{slave, static_cast<uint8_t>(function | 0x80), code};
  append_crc(f);
  return f;
}

ParseResult parse_request(std::span<const uint8_t> b) {
  ParseResult r;
  if (b.size() < 2) return r;
  const uint8_t fc = b[1];
  std::size_t length = 0;
  if (fc == kFcReadInput || fc == kFcReadHolding) {
    length = 8;
  } else if (fc == kFcWriteMultiple) {
    if (b.size() < 7) return r;
    length = 9 + b[6];
  } else if (fc == kFcReadWrite) {
    if (b.size() < 11) return r;
    length = 13 + b[10];
  } else {
    r.status = ParseStatus::kUnsupported;
    return r;
  }
  if (b.size() < length) return r;
  const auto frame = b.first(length);
  r.length = length;
  if (!crc_ok(frame)) {
    r.status = ParseStatus::kBadCrc;
    return r;
  }
  r.status = ParseStatus::kOk;
  r.request.slave = b[0];
  r.request.function = fc;
  std::size_t values_at = 0;
  std::size_t n_values = 0;
  if (fc == kFcReadInput || fc == kFcReadHolding) {
    r.request.read_address = get16(b, 2);
    r.request.read_count = get16(b, 4);
  } else if (fc == kFcWriteMultiple) {
    r.request.write_address = get16(b, 2);
    n_values = get16(b, 4);
    values_at = 7;
  } else {
    r.request.read_address = get16(b, 2);
    r.request.read_count = get16(b, 4);
    r.request.write_address = get16(b, 6);
    n_values = get16(b, 8);
    values_at = 11;
  }
  if (2 * n_values != static_cast<std::size_t>(b[values_at - 1]) && n_values != 0) {
    r.status = ParseStatus::kUnsupported;
    return r;
  }
  for (std::size_t i = 0; i < n_values; ++i) r.request.write_values.push_back(get16(b, values_at + 2 * i));
  return r;
}

std::size_t reply_length(const RtuRequest& request) {
  if (request.function == kFcWriteMultiple) return 8;
  return 5 + 2 * static_cast<std::size_t>(request.read_count);
}

std::string to_hex(std::span<const uint8_t> bytes) {
  std::string out;
  char buf[4];
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    std::snprintf(buf, sizeof(buf), "%02X", bytes[i]);
    if (i != 0) out += ' ';
    out += buf;
  }
  return out;
}

}  // namespace egomi::gripper
