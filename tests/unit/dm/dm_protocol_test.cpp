// Golden-byte tests of the Damiao codec (services/dm/dm_protocol.hpp). Every expected value
// is worked out by hand from PROTOCOLS.md §3 in the comment next to it:
//   u = trunc((clamp(x) - min) * (2^bits - 1) / (max - min)),  x = u * (max - min) / (2^bits - 1) + min
#include "services/dm/dm_protocol.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace egomi::can::dm {
namespace {

using Bytes = std::vector<uint8_t>;

Bytes bytes(const Payload& p) { return Bytes(p.begin(), p.end()); }

const MotorLimits kDM4310 = model_limits(MotorModel::kDM4310);  // 12.5 / 30 / 10
const MotorLimits kDM4340 = model_limits(MotorModel::kDM4340);  // 12.5 / 10 / 28

TEST(DmFixedPoint, ZeroRadiansTruncatesTo0x7FFF) {
  // (0 + 12.5) * 65535 / 25 = 32767.5 -> trunc 32767 = 0x7FFF (I2RT's encoder, not 0x8000).
  EXPECT_EQ(float_to_uint(0.0, -12.5, 12.5, 16), 0x7FFFu);
  // 0x7FFF decodes to 32767 * 25 / 65535 - 12.5 = -0.000190737...
  EXPECT_NEAR(uint_to_float(0x7FFF, -12.5, 12.5, 16), -0.00019073777, 1e-10);
}

TEST(DmFixedPoint, Kp10IsRaw81AndDecodesTo9_89) {
  // 10 * 4095 / 500 = 81.9 -> 81; 81 * 500 / 4095 = 9.89010989...
  EXPECT_EQ(float_to_uint(10.0, 0.0, kKpMax_Nm_per_rad, 12), 81u);
  EXPECT_NEAR(uint_to_float(81, 0.0, kKpMax_Nm_per_rad, 12), 9.8901098901, 1e-9);
}

TEST(DmFixedPoint, RangeEnds) {
  EXPECT_EQ(float_to_uint(-12.5, -12.5, 12.5, 16), 0u);
  EXPECT_EQ(float_to_uint(12.5, -12.5, 12.5, 16), 0xFFFFu);
  EXPECT_EQ(float_to_uint(-30.0, -30.0, 30.0, 12), 0u);
  EXPECT_EQ(float_to_uint(30.0, -30.0, 30.0, 12), 0xFFFu);
  EXPECT_DOUBLE_EQ(uint_to_float(0, -12.5, 12.5, 16), -12.5);
  EXPECT_DOUBLE_EQ(uint_to_float(0xFFFF, -12.5, 12.5, 16), 12.5);
  EXPECT_DOUBLE_EQ(uint_to_float(0xFFF, 0.0, 5.0, 12), 5.0);
}

TEST(DmFixedPoint, ClampsBeyondTheRange) {
  EXPECT_EQ(float_to_uint(13.0, -12.5, 12.5, 16), 0xFFFFu);
  EXPECT_EQ(float_to_uint(-1e9, -12.5, 12.5, 16), 0u);
  EXPECT_EQ(float_to_uint(std::numeric_limits<double>::infinity(), 0.0, 500.0, 12), 0xFFFu);
  EXPECT_EQ(float_to_uint(-std::numeric_limits<double>::infinity(), 0.0, 500.0, 12), 0u);
  // Codes above 2^bits - 1 are masked to the field.
  EXPECT_DOUBLE_EQ(uint_to_float(0x1FFF, 0.0, 5.0, 12), 5.0);
}

TEST(DmFixedPoint, NanEncodesAsMin) {
  EXPECT_EQ(float_to_uint(std::nan(""), -12.5, 12.5, 16), 0u);
  EXPECT_EQ(float_to_uint(std::nan(""), 0.0, 500.0, 12), 0u);
}

TEST(DmFixedPoint, DegenerateRangeEncodesZeroAndDecodesMin) {
  EXPECT_EQ(float_to_uint(1.0, 0.0, 0.0, 16), 0u);
  EXPECT_DOUBLE_EQ(uint_to_float(100, 2.0, 2.0, 16), 2.0);
}

TEST(DmFixedPoint, RandomRoundTripWithinOneLsb) {
  const uint32_t seed = 20261213;
  std::mt19937 rng(seed);
  struct Field {
    double min, max;
    int bits;
  };
  const Field fields[] = {{-12.5, 12.5, 16}, {-30.0, 30.0, 12}, {-10.0, 10.0, 12},
                          {0.0, 500.0, 12},  {0.0, 5.0, 12},    {-54.0, 54.0, 12}};
  for (const auto& f : fields) {
    std::uniform_real_distribution<double> dist(f.min, f.max);
    const double lsb = (f.max - f.min) / static_cast<double>((1u << f.bits) - 1u);
    for (int i = 0; i < 20000; ++i) {
      const double x = dist(rng);
      const double back = uint_to_float(float_to_uint(x, f.min, f.max, f.bits), f.min, f.max, f.bits);
      // Truncation: the decoded value is at most one LSB below x, never above it (plus
      // rounding of the double arithmetic).
      ASSERT_LE(back, x + 1e-9) << "seed " << seed << " x " << x << " bits " << f.bits;
      ASSERT_GT(back, x - lsb - 1e-9) << "seed " << seed << " x " << x << " bits " << f.bits;
    }
  }
}

TEST(DmMit, GoldenFrames) {
  // DM4310, p 0, v 0, kp 10, kd 1, t 0:
  //   p 0x7FFF; v 30*4095/60 = 2047.5 -> 0x7FF; kp 81 = 0x051; kd 1*4095/5 = 819 = 0x333;
  //   t 10*4095/20 = 2047.5 -> 0x7FF
  //   D0 7F D1 FF D2 7F D3 F|0 D4 51 D5 33 D6 3|7 D7 FF
  EXPECT_EQ(bytes(encode_mit({0.0, 0.0, 10.0, 1.0, 0.0}, kDM4310)),
            (Bytes{0x7F, 0xFF, 0x7F, 0xF0, 0x51, 0x33, 0x37, 0xFF}));
  // DM4340, p 1, v -2, kp 80, kd 5, t 3.5:
  //   p 13.5*65535/25 = 35388.9 -> 35388 = 0x8A3C; v 8*4095/20 = 1638 = 0x666;
  //   kp 80*4095/500 = 655.2 -> 655 = 0x28F; kd 0xFFF; t 31.5*4095/56 = 2303.44 -> 0x8FF
  EXPECT_EQ(bytes(encode_mit({1.0, -2.0, 80.0, 5.0, 3.5}, kDM4340)),
            (Bytes{0x8A, 0x3C, 0x66, 0x62, 0x8F, 0xFF, 0xF8, 0xFF}));
  // Everything clamped: p max, v min, kp max, kd min, t min.
  EXPECT_EQ(bytes(encode_mit({100.0, -100.0, 1000.0, -1.0, -50.0}, kDM4310)),
            (Bytes{0xFF, 0xFF, 0x00, 0x0F, 0xFF, 0x00, 0x00, 0x00}));
}

TEST(DmMit, DecodeIsTheInverse) {
  const Payload frame{0x8A, 0x3C, 0x66, 0x62, 0x8F, 0xFF, 0xF8, 0xFF};
  const MitCommand c = decode_mit(frame, kDM4340);
  EXPECT_NEAR(c.position_rad, 35388.0 * 25.0 / 65535.0 - 12.5, 1e-12);
  EXPECT_NEAR(c.velocity_rad_s, -2.0, 1e-12);  // 1638 is exact: 1638 * 20 / 4095 = 8
  EXPECT_NEAR(c.kp_Nm_per_rad, 655.0 * 500.0 / 4095.0, 1e-12);
  EXPECT_DOUBLE_EQ(c.kd_Nm_s_per_rad, 5.0);
  EXPECT_NEAR(c.torque_Nm, 2303.0 * 56.0 / 4095.0 - 28.0, 1e-12);
}

TEST(DmMit, NanFieldsEncodeAsTheirMinimum) {
  // Callers reject NaN first; if one slips through, each NaN field becomes its range minimum
  // (p -12.5, v -30, kp 0, kd 0, t -10), never a random code. Here p and t are NaN.
  const double nan = std::nan("");
  EXPECT_EQ(bytes(encode_mit({nan, 0.0, 10.0, 1.0, nan}, kDM4310)),
            (Bytes{0x00, 0x00, 0x7F, 0xF0, 0x51, 0x33, 0x30, 0x00}));
}

TEST(DmMit, RandomFrameRoundTripWithinOneLsbPerField) {
  const uint32_t seed = 4340;
  std::mt19937 rng(seed);
  const MotorLimits l = kDM4340;
  std::uniform_real_distribution<double> p(-l.pmax_rad, l.pmax_rad), v(-l.vmax_rad_s, l.vmax_rad_s),
      kp(0.0, kKpMax_Nm_per_rad), kd(0.0, kKdMax_Nm_s_per_rad), t(-l.tmax_Nm, l.tmax_Nm);
  for (int i = 0; i < 20000; ++i) {
    const MitCommand c{p(rng), v(rng), kp(rng), kd(rng), t(rng)};
    const MitCommand back = decode_mit(encode_mit(c, l), l);
    ASSERT_NEAR(back.position_rad, c.position_rad, 25.0 / 65535 + 1e-9) << "seed " << seed << " i " << i;
    ASSERT_NEAR(back.velocity_rad_s, c.velocity_rad_s, 20.0 / 4095 + 1e-9) << "seed " << seed << " i " << i;
    ASSERT_NEAR(back.kp_Nm_per_rad, c.kp_Nm_per_rad, 500.0 / 4095 + 1e-9) << "seed " << seed << " i " << i;
    ASSERT_NEAR(back.kd_Nm_s_per_rad, c.kd_Nm_s_per_rad, 5.0 / 4095 + 1e-9) << "seed " << seed << " i " << i;
    ASSERT_NEAR(back.torque_Nm, c.torque_Nm, 56.0 / 4095 + 1e-9) << "seed " << seed << " i " << i;
  }
}

TEST(DmMit, DampingCommand) {
  const MitCommand c = damping_command(1.5);
  EXPECT_EQ(c.kp_Nm_per_rad, 0.0);
  EXPECT_EQ(c.kd_Nm_s_per_rad, 1.5);
  EXPECT_EQ(c.position_rad, 0.0);
  EXPECT_EQ(c.velocity_rad_s, 0.0);
  EXPECT_EQ(c.torque_Nm, 0.0);
}

TEST(DmFeedback, GoldenBytesDecoded) {
  // D0 0x13: state 1 (enabled), id nibble 3. p 0x8000 = 32768 -> 32768*25/65535 - 12.5;
  // v 0x800 = 2048 -> 2048*60/4095 - 30; t 0x7FF = 2047 -> 2047*20/4095 - 10; 40 °C, 45 °C.
  const Payload frame{0x13, 0x80, 0x00, 0x80, 0x07, 0xFF, 0x28, 0x2D};
  const Feedback f = decode_feedback(frame, kDM4310);
  EXPECT_EQ(f.state, 0x1);
  EXPECT_EQ(f.id_nibble, 0x3);
  EXPECT_NEAR(f.position_rad, 32768.0 * 25.0 / 65535.0 - 12.5, 1e-12);
  EXPECT_NEAR(f.velocity_rad_s, 2048.0 * 60.0 / 4095.0 - 30.0, 1e-12);
  EXPECT_NEAR(f.torque_Nm, 2047.0 * 20.0 / 4095.0 - 10.0, 1e-12);
  EXPECT_EQ(f.temp_mosfet_C, 40.0);
  EXPECT_EQ(f.temp_rotor_C, 45.0);
}

TEST(DmFeedback, FaultNibble) {
  // 0xA5: overcurrent on motor 5; the rest all zero -> range minima, 0 °C.
  const Payload frame{0xA5, 0, 0, 0, 0, 0, 0, 0};
  const Feedback f = decode_feedback(frame, kDM4340);
  EXPECT_EQ(f.state, 0xA);
  EXPECT_EQ(f.id_nibble, 0x5);
  EXPECT_TRUE(is_fault(f.state));
  EXPECT_DOUBLE_EQ(f.position_rad, -12.5);
  EXPECT_DOUBLE_EQ(f.velocity_rad_s, -10.0);
  EXPECT_DOUBLE_EQ(f.torque_Nm, -28.0);
}

TEST(DmFeedback, EncodeGoldenAndRoundTrip) {
  Feedback f;
  f.state = 0x1;
  f.id_nibble = 0x2;
  f.position_rad = 0.0;   // 0x7FFF
  f.velocity_rad_s = 0.0; // 0x7FF
  f.torque_Nm = 0.0;      // 0x7FF
  f.temp_mosfet_C = 30.4; // rounds to 30 = 0x1E
  f.temp_rotor_C = 300.0; // clamps to 255
  EXPECT_EQ(bytes(encode_feedback(f, kDM4310)), (Bytes{0x12, 0x7F, 0xFF, 0x7F, 0xF7, 0xFF, 0x1E, 0xFF}));
  f.id_nibble = 0x17;  // only the low nibble goes on the wire
  f.state = 0xD;
  const Feedback back = decode_feedback(encode_feedback(f, kDM4310), kDM4310);
  EXPECT_EQ(back.state, 0xD);
  EXPECT_EQ(back.id_nibble, 0x7);
}

TEST(DmSpecial, GoldenFrames) {
  EXPECT_EQ(bytes(encode_special(Special::kEnable)), (Bytes{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFC}));
  EXPECT_EQ(bytes(encode_special(Special::kDisable)), (Bytes{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFD}));
  EXPECT_EQ(bytes(encode_special(Special::kSetZero)), (Bytes{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFE}));
  EXPECT_EQ(bytes(encode_special(Special::kClearError)),
            (Bytes{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFB}));
}

TEST(DmSpecial, Decode) {
  for (Special s : {Special::kEnable, Special::kDisable, Special::kSetZero, Special::kClearError}) {
    const Payload p = encode_special(s);
    EXPECT_EQ(decode_special(p), s);
  }
  const Bytes all_ff(8, 0xFF);  // 0xFF is not a code
  EXPECT_FALSE(decode_special(all_ff).has_value());
  const Bytes seven{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFC};  // wrong length
  EXPECT_FALSE(decode_special(seven).has_value());
  const Bytes mit{0x7F, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFC};  // D0 not 0xFF
  EXPECT_FALSE(decode_special(mit).has_value());
  EXPECT_EQ(special_name(Special::kEnable), "enable");
  EXPECT_EQ(special_name(Special::kClearError), "clear_error");
}

TEST(DmState, NamesIncludingUnknownCodes) {
  EXPECT_EQ(state_name(0x0), "disabled");
  EXPECT_EQ(state_name(0x1), "enabled");
  EXPECT_EQ(state_name(0x8), "overvoltage");
  EXPECT_EQ(state_name(0x9), "undervoltage");
  EXPECT_EQ(state_name(0xA), "overcurrent");
  EXPECT_EQ(state_name(0xB), "mosfet_overtemperature");
  EXPECT_EQ(state_name(0xC), "coil_overtemperature");
  EXPECT_EQ(state_name(0xD), "lost_communication");
  EXPECT_EQ(state_name(0xE), "overload");
  EXPECT_EQ(state_name(0x5), "unknown_0x5");
  EXPECT_EQ(state_name(0xF), "unknown_0xF");
  EXPECT_FALSE(is_fault(0x0));
  EXPECT_FALSE(is_fault(0x1));
  EXPECT_TRUE(is_fault(0x5));
  EXPECT_TRUE(is_fault(0xD));
}

TEST(DmModel, TableAndParse) {
  EXPECT_EQ(model_limits(MotorModel::kDM4340).vmax_rad_s, 10.0);
  EXPECT_EQ(model_limits(MotorModel::kDM4340).tmax_Nm, 28.0);
  EXPECT_EQ(model_limits(MotorModel::kDM4310).vmax_rad_s, 30.0);
  EXPECT_EQ(model_limits(MotorModel::kDM4310).tmax_Nm, 10.0);
  EXPECT_EQ(model_limits(MotorModel::kDM3507).vmax_rad_s, 50.0);
  EXPECT_EQ(model_limits(MotorModel::kDM3507).tmax_Nm, 5.0);
  EXPECT_EQ(model_limits(MotorModel::kDM8009).vmax_rad_s, 45.0);
  EXPECT_EQ(model_limits(MotorModel::kDM8009).tmax_Nm, 54.0);
  EXPECT_EQ(model_limits(MotorModel::kDM6248).vmax_rad_s, 20.0);
  EXPECT_EQ(model_limits(MotorModel::kDM6248).tmax_Nm, 120.0);
  for (auto m : {MotorModel::kDM4310, MotorModel::kDM4340, MotorModel::kDM3507, MotorModel::kDM8009,
                 MotorModel::kDM6248}) {
    EXPECT_EQ(model_limits(m).pmax_rad, 12.5);
    EXPECT_EQ(parse_model(model_name(m)), m);
  }
  EXPECT_EQ(model_name(MotorModel::kDM4310), "DM4310");
  EXPECT_EQ(parse_model("dm4340"), MotorModel::kDM4340);
  EXPECT_FALSE(parse_model("DM9999").has_value());
  EXPECT_FALSE(parse_model("").has_value());
  EXPECT_FALSE(parse_model("DM43100").has_value());
}

TEST(DmRegister, GoldenRequests) {
  // Read PMAX (21 = 0x15) of motor 1.
  EXPECT_EQ(bytes(encode_register({1, RegisterOp::kRead, 21, 0})),
            (Bytes{0x01, 0x00, 0x33, 0x15, 0x00, 0x00, 0x00, 0x00}));
  // Write TIMEOUT (9) = 2000 (0x7D0, 100 ms) to motor 2, little-endian.
  EXPECT_EQ(bytes(encode_register({2, RegisterOp::kWrite, 9, 2000})),
            (Bytes{0x02, 0x00, 0x55, 0x09, 0xD0, 0x07, 0x00, 0x00}));
  // Write VMAX (22 = 0x16) = 30.0f (0x41F00000) to motor 0x104 (idL 04, idH 01).
  EXPECT_EQ(bytes(encode_register({0x104, RegisterOp::kWrite, 22, float_bits(30.0f)})),
            (Bytes{0x04, 0x01, 0x55, 0x16, 0x00, 0x00, 0xF0, 0x41}));
  EXPECT_EQ(bytes(encode_register({3, RegisterOp::kSave, 0, 0})),
            (Bytes{0x03, 0x00, 0xAA, 0x00, 0x00, 0x00, 0x00, 0x00}));
  EXPECT_EQ(bytes(encode_register({3, RegisterOp::kRefresh, 0, 0})),
            (Bytes{0x03, 0x00, 0xCC, 0x00, 0x00, 0x00, 0x00, 0x00}));
}

TEST(DmRegister, DecodeReplyAndMatch) {
  // Reply of motor 1 to "read PMAX": echo of D0-D3, 12.5f = 0x41480000 in D4-D7.
  const Bytes reply{0x01, 0x00, 0x33, 0x15, 0x00, 0x00, 0x48, 0x41};
  const auto m = decode_register(reply);
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->motor_id, 1);
  EXPECT_EQ(m->op, RegisterOp::kRead);
  EXPECT_EQ(m->rid, 21);
  EXPECT_EQ(m->raw, 0x41480000u);
  EXPECT_EQ(bits_float(m->raw), 12.5f);
  const RegisterMessage request{1, RegisterOp::kRead, 21, 0};
  EXPECT_TRUE(is_register_reply(reply, request));
  EXPECT_FALSE(is_register_reply(reply, RegisterMessage{1, RegisterOp::kRead, 22, 0}));
  EXPECT_FALSE(is_register_reply(reply, RegisterMessage{2, RegisterOp::kRead, 21, 0}));
  EXPECT_FALSE(is_register_reply(reply, RegisterMessage{1, RegisterOp::kWrite, 21, 0}));
  const Bytes short_reply{0x01, 0x00, 0x33, 0x15};
  EXPECT_FALSE(is_register_reply(short_reply, request));
  // A feedback frame is not a reply (D2 0x80 is no op), nor is anything shorter than 4 bytes.
  EXPECT_FALSE(decode_register(Bytes{0x11, 0x7F, 0x80, 0x7F, 0xF7, 0xFF, 0x19, 0x19}).has_value());
  EXPECT_FALSE(decode_register(Bytes{0x01, 0x00, 0x33}).has_value());
  // A 4-byte read request decodes with value 0.
  const auto four = decode_register(Bytes{0x01, 0x00, 0x33, 0x0A});
  ASSERT_TRUE(four.has_value());
  EXPECT_EQ(four->rid, 10);
  EXPECT_EQ(four->raw, 0u);
}

TEST(DmRegister, NamesAndTypes) {
  EXPECT_EQ(register_name(7), "MST_ID");
  EXPECT_EQ(register_name(8), "ESC_ID");
  EXPECT_EQ(register_name(9), "TIMEOUT");
  EXPECT_EQ(register_name(10), "CTRL_MODE");
  EXPECT_EQ(register_name(21), "PMAX");
  EXPECT_EQ(register_name(22), "VMAX");
  EXPECT_EQ(register_name(23), "TMAX");
  EXPECT_EQ(register_name(42), "unknown_42");
  for (uint8_t rid : {7, 8, 9, 10}) EXPECT_FALSE(register_is_float(rid)) << int{rid};
  for (uint8_t rid : {21, 22, 23}) EXPECT_TRUE(register_is_float(rid)) << int{rid};
}

TEST(DmRegister, FloatBitsRoundTrip) {
  EXPECT_EQ(float_bits(12.5f), 0x41480000u);
  EXPECT_EQ(float_bits(1.0f), 0x3F800000u);
  EXPECT_EQ(float_bits(-2.0f), 0xC0000000u);
  for (float v : {0.0f, -0.0f, 12.566f, 28.0f, 1e-30f, 3.4e38f}) {
    EXPECT_EQ(float_bits(bits_float(float_bits(v))), float_bits(v));
  }
  EXPECT_TRUE(std::isnan(bits_float(0x7FC00000u)));
}

}  // namespace
}  // namespace egomi::can::dm
