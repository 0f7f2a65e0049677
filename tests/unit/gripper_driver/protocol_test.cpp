// Golden bytes: the frames of the Robotiq 2F-85 manual (reference PROTOCOLS.md §4), built
// by the pure protocol layer, and the status bytes decoded with their names.
#include <gtest/gtest.h>

#include "gripper_driver/modbus_rtu.hpp"
#include "gripper_driver/robotiq_registers.hpp"

namespace egomi::gripper {
namespace {

Bytes hex(const std::string& text) {
  Bytes out;
  for (std::size_t i = 0; i + 2 <= text.size(); i += 3) {
    out.push_back(static_cast<uint8_t>(std::stoi(text.substr(i, 2), nullptr, 16)));
  }
  return out;
}

TEST(ModbusCrc, MatchesTheManualsFrames) {
  for (const char* frame : {"09 10 03 E8 00 03 06 00 00 00 00 00 00 73 30",
                            "09 10 03 E8 00 03 06 01 00 00 00 00 00 72 E1",
                            "09 10 03 E8 00 03 01 30", "09 04 07 D0 00 01 30 0F",
                            "09 04 02 11 00 54 A1", "09 04 02 31 00 4D 61"}) {
    EXPECT_TRUE(crc_ok(hex(frame))) << frame;
  }
  // The CRC-16/MODBUS check value of "123456789".
  const std::string check = "123456789";
  EXPECT_EQ(crc16_modbus(Bytes(check.begin(), check.end())), 0x4B37);
  Bytes bad = hex("09 04 07 D0 00 01 30 0E");
  EXPECT_FALSE(crc_ok(bad));
}

TEST(RobotiqFrames, ResetActivateAndPollAreTheManualsBytes) {
  EXPECT_EQ(to_hex(write_registers_request(9, kCommandAddress, CommandRegisters::reset().to_registers())),
            "09 10 03 E8 00 03 06 00 00 00 00 00 00 73 30");
  EXPECT_EQ(to_hex(write_registers_request(9, kCommandAddress, CommandRegisters::activate().to_registers())),
            "09 10 03 E8 00 03 06 01 00 00 00 00 00 72 E1");
  EXPECT_EQ(to_hex(write_registers_reply(9, kCommandAddress, 3)), "09 10 03 E8 00 03 01 30");
  EXPECT_EQ(to_hex(read_input_registers_request(9, kStatusAddress, 1)), "09 04 07 D0 00 01 30 0F");
}

TEST(RobotiqFrames, StatusRepliesDecodeWithNames) {
  const Bytes activating = hex("09 04 02 11 00 54 A1");
  const Bytes activated = hex("09 04 02 31 00 4D 61");
  const uint16_t a = static_cast<uint16_t>((activating[3] << 8) | activating[4]);
  const uint16_t b = static_cast<uint16_t>((activated[3] << 8) | activated[4]);
  const StatusRegisters sa = StatusRegisters::from_registers(&a, 1);
  const StatusRegisters sb = StatusRegisters::from_registers(&b, 1);
  EXPECT_TRUE(sa.gACT);
  EXPECT_EQ(activation_name(sa.gSTA), "activating");
  EXPECT_EQ(activation_name(sb.gSTA), "activated");
  EXPECT_TRUE(sb.activated());
  EXPECT_EQ(object_name(sb.gOBJ), "moving");
  EXPECT_EQ(to_hex(read_registers_reply(9, kFcReadInput, std::span<const uint16_t>(&b, 1))),
            "09 04 02 31 00 4D 61");
}

TEST(RobotiqRegisters, CommandBitsAndBytesRoundTrip) {
  CommandRegisters c = CommandRegisters::go_to(0xE4, 0xFF, 0x32);
  c.rATR = true;
  c.rARD = true;
  const Registers r = c.to_registers();
  EXPECT_EQ(r[0], 0x3900);  // rACT | rGTO | rATR | rARD
  EXPECT_EQ(r[1], 0x00E4);
  EXPECT_EQ(r[2], 0xFF32);
  EXPECT_EQ(CommandRegisters::from_registers(r), c);
  EXPECT_EQ(to_hex(write_registers_request(9, kCommandAddress, CommandRegisters::go_to(0xFF, 0xFF, 0xFF).to_registers())),
            "09 10 03 E8 00 03 06 09 00 00 FF FF FF 42 29");
}

TEST(RobotiqRegisters, StatusFieldsFaultNibblesAndObjectCodes) {
  // byte0 0xB9: gACT, gGTO, gSTA 3, gOBJ 2; byte2 0x3E: kFLT 3, gFLT 0x0E; gPR 0xE4, gPO 0x87, gCU 0x20.
  const uint16_t regs[3] = {0xB900, 0x3EE4, 0x8720};
  const StatusRegisters s = StatusRegisters::from_registers(regs, 3);
  EXPECT_TRUE(s.gACT);
  EXPECT_TRUE(s.gGTO);
  EXPECT_TRUE(s.activated());
  EXPECT_EQ(s.gOBJ, ObjectStatus::kContactClosing);
  EXPECT_EQ(object_name(s.gOBJ), "contact_closing");
  EXPECT_EQ(s.gFLT, 0x0E);
  EXPECT_EQ(s.kFLT, 0x3);
  EXPECT_EQ(s.gPR, 0xE4);
  EXPECT_EQ(s.gPO, 0x87);
  EXPECT_EQ(s.gCU, 0x20);
  const Registers back = s.to_registers();
  EXPECT_EQ(back[0], regs[0]);
  EXPECT_EQ(back[1], regs[1]);
  EXPECT_EQ(back[2], regs[2]);
  EXPECT_EQ(fault_name(0x0E), "overcurrent");
}

TEST(RobotiqRegisters, EveryFaultCodeHasItsNameAndClass) {
  const struct { uint8_t code; const char* name; bool major; } faults[] = {
      {0x00, "", false}, {0x05, "action_delayed", false}, {0x07, "activation_bit_not_set", false},
      {0x08, "over_temperature", false}, {0x09, "no_communication", false},
      {0x0A, "undervoltage", true}, {0x0B, "auto_release_in_progress", true},
      {0x0C, "internal_fault", true}, {0x0D, "activation_fault", true},
      {0x0E, "overcurrent", true}, {0x0F, "auto_release_complete", true},
      {0x03, "unknown", false}};
  for (const auto& f : faults) {
    EXPECT_EQ(fault_name(f.code), f.name) << int(f.code);
    EXPECT_EQ(is_major_fault(f.code), f.major) << int(f.code);
  }
}

TEST(RtuParser, FramesRequestsAndRejectsBadCrc) {
  const Bytes poll = read_input_registers_request(9, kStatusAddress, 3);
  EXPECT_EQ(to_hex(poll), "09 04 07 D0 00 03 B1 CE");
  ParseResult r = parse_request(Bytes(poll.begin(), poll.begin() + 5));
  EXPECT_EQ(r.status, ParseStatus::kIncomplete);
  r = parse_request(poll);
  ASSERT_EQ(r.status, ParseStatus::kOk);
  EXPECT_EQ(r.length, 8U);
  EXPECT_EQ(r.request.read_address, kStatusAddress);
  EXPECT_EQ(r.request.read_count, 3);

  const Registers cmd = CommandRegisters::go_to(100, 200, 50).to_registers();
  const Bytes rw = read_write_registers_request(9, kStatusAddress, 3, kCommandAddress, cmd);
  r = parse_request(rw);
  ASSERT_EQ(r.status, ParseStatus::kOk);
  EXPECT_EQ(r.length, rw.size());
  EXPECT_EQ(r.request.function, kFcReadWrite);
  EXPECT_EQ(r.request.write_address, kCommandAddress);
  EXPECT_EQ(r.request.write_values, std::vector<uint16_t>(cmd.begin(), cmd.end()));
  EXPECT_EQ(reply_length(r.request), 11U);

  Bytes bad = write_registers_request(9, kCommandAddress, cmd);
  bad[8] ^= 0x01;
  r = parse_request(bad);
  EXPECT_EQ(r.status, ParseStatus::kBadCrc);
  EXPECT_EQ(r.length, bad.size());
  EXPECT_EQ(parse_request(hex("09 2B 0E 01")).status, ParseStatus::kUnsupported);
}

}  // namespace
}  // namespace egomi::gripper
