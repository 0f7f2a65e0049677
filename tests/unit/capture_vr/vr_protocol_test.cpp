// The page protocol parser: a full frame, a pong, informational messages, and every
// rejection reason (bad JSON, not an object, unknown type, missing and mistyped fields,
// out-of-range and non-finite numbers, bad quaternions, deep nesting), never a throw.
#include <gtest/gtest.h>

#include <string>

#include "capture_svc/vr/vr_protocol.hpp"

namespace egomi::capture {
namespace {

const char* kFrame = R"({"type":"frame","seq":7,"t_display_ms":1234.5,"t_sent_ms":1220.25,"space":"local-floor",
  "head":{"tracked":true,"emulated":false,"p":[0.1,1.6,-0.2],"q":[0,0.149438,0,0.988771]},
  "left":{"tracked":true,"p":[-0.2,1.1,-0.4],"q":[-0.247404,0,0,0.968912],
          "gamepad":{"trigger":0.5,"squeeze":0.25,"buttons":17,"thumbstick":[0.5,-0.25]}},
  "right":{"tracked":false,"gamepad":{"trigger":1,"squeeze":0,"buttons":0,"thumbstick":[0,0]}}})";

std::string with(const std::string& from, const std::string& to) {
  std::string s = kFrame;
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  s.replace(at, from.size(), to);
  return s;
}

ParseError error_of(const std::string& text) {
  const ParseResult r = parse_page_message(text);
  EXPECT_EQ(r.message.has_value(), r.error == ParseError::kNone);
  return r.error;
}

TEST(VrProtocol, ParsesAFullFrame) {
  const ParseResult r = parse_page_message(kFrame);
  ASSERT_EQ(r.error, ParseError::kNone) << r.detail;
  const auto* f = std::get_if<PageFrame>(&*r.message);
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->seq, 7U);
  EXPECT_DOUBLE_EQ(f->t_display_ms, 1234.5);
  EXPECT_DOUBLE_EQ(f->t_sent_ms, 1220.25);
  EXPECT_EQ(f->space, "local-floor");
  EXPECT_TRUE(f->head_tracked);
  EXPECT_DOUBLE_EQ(f->X_SH.p[1], 1.6);
  EXPECT_DOUBLE_EQ(f->X_SH.q[3], 0.988771);
  ASSERT_TRUE(f->left.has_value());
  EXPECT_TRUE(f->left->tracked);
  EXPECT_TRUE(f->left->has_gamepad);
  EXPECT_DOUBLE_EQ(f->left->trigger, 0.5);
  EXPECT_DOUBLE_EQ(f->left->squeeze, 0.25);
  EXPECT_EQ(f->left->buttons, 17U);
  EXPECT_DOUBLE_EQ(f->left->thumbstick[1], -0.25);
  ASSERT_TRUE(f->right.has_value());
  EXPECT_FALSE(f->right->tracked);
  EXPECT_DOUBLE_EQ(f->right->trigger, 1.0);
}

TEST(VrProtocol, AbsentOrNullControllersAndUntrackedHead) {
  const ParseResult r = parse_page_message(
      R"({"type":"frame","seq":0,"t_display_ms":0,"t_sent_ms":0,"space":"local","head":{"tracked":false},"left":null})");
  ASSERT_EQ(r.error, ParseError::kNone) << r.detail;
  const auto& f = std::get<PageFrame>(*r.message);
  EXPECT_FALSE(f.head_tracked);
  EXPECT_FALSE(f.left.has_value());
  EXPECT_FALSE(f.right.has_value());
}

TEST(VrProtocol, ControllerWithoutGamepad) {
  const ParseResult r = parse_page_message(with(
      R"(,"gamepad":{"trigger":1,"squeeze":0,"buttons":0,"thumbstick":[0,0]}})", "}"));
  ASSERT_EQ(r.error, ParseError::kNone) << r.detail;
  EXPECT_FALSE(std::get<PageFrame>(*r.message).right->has_gamepad);
}

TEST(VrProtocol, PongAndInfo) {
  ParseResult r = parse_page_message(R"({"type":"pong","id":4000000000,"t_page_ms":5001.125})");
  ASSERT_EQ(r.error, ParseError::kNone) << r.detail;
  const auto& pong = std::get<PagePong>(*r.message);
  EXPECT_EQ(pong.id, 4000000000U);
  EXPECT_DOUBLE_EQ(pong.t_page_ms, 5001.125);
  r = parse_page_message(R"({"type":"hello","user_agent":"x"})");
  ASSERT_EQ(r.error, ParseError::kNone);
  EXPECT_EQ(std::get<PageInfo>(*r.message).type, "hello");
  EXPECT_NE(std::get<PageInfo>(*r.message).text.find("user_agent"), std::string::npos);
}

TEST(VrProtocol, RejectsWhatIsNotAMessage) {
  EXPECT_EQ(error_of(""), ParseError::kBadJson);
  EXPECT_EQ(error_of("{\"type\":\"frame\""), ParseError::kBadJson);
  EXPECT_EQ(error_of("{\"type\":\"frame\",\"seq\":NaN}"), ParseError::kBadJson);
  EXPECT_EQ(error_of("\xff\xfe{}"), ParseError::kBadJson);
  EXPECT_EQ(error_of("[1,2,3]"), ParseError::kNotObject);
  EXPECT_EQ(error_of("42"), ParseError::kNotObject);
  EXPECT_EQ(error_of("{}"), ParseError::kUnknownType);
  EXPECT_EQ(error_of(R"({"type":3})"), ParseError::kUnknownType);
  EXPECT_EQ(error_of(R"({"type":"teleport"})"), ParseError::kUnknownType);
}

TEST(VrProtocol, RejectsMissingAndMistypedFields) {
  EXPECT_EQ(error_of(with(R"("seq":7,)", "")), ParseError::kMissingField);
  EXPECT_EQ(error_of(with(R"("seq":7)", R"("seq":-1)")), ParseError::kWrongType);
  EXPECT_EQ(error_of(with(R"("seq":7)", R"("seq":7.5)")), ParseError::kWrongType);
  EXPECT_EQ(error_of(with(R"("seq":7)", R"("seq":"7")")), ParseError::kWrongType);
  EXPECT_EQ(error_of(with(R"("t_display_ms":1234.5)", R"("t_display_ms":null)")), ParseError::kMissingField);
  EXPECT_EQ(error_of(with(R"("space":"local-floor")", R"("space":1)")), ParseError::kWrongType);
  EXPECT_EQ(error_of(with(R"("tracked":true,"emulated")", R"("tracked":1,"emulated")")), ParseError::kWrongType);
  EXPECT_EQ(error_of(with(R"("p":[0.1,1.6,-0.2])", R"("p":[0.1,1.6])")), ParseError::kWrongType);
  EXPECT_EQ(error_of(with(R"("p":[0.1,1.6,-0.2])", R"("p":[0.1,"1.6",-0.2])")), ParseError::kWrongType);
  EXPECT_EQ(error_of(with(R"("p":[0.1,1.6,-0.2],)", "")), ParseError::kMissingField);
  EXPECT_EQ(error_of(with(R"("left":{)", R"("left":[],"x":{)")), ParseError::kWrongType);
  EXPECT_EQ(error_of(with(R"("thumbstick":[0.5,-0.25])", R"("thumbstick":[0.5])")), ParseError::kWrongType);
  EXPECT_EQ(error_of(R"({"type":"pong","id":1.5,"t_page_ms":1})"), ParseError::kWrongType);
  EXPECT_EQ(error_of(R"({"type":"pong","id":4294967296,"t_page_ms":1})"), ParseError::kWrongType);
  EXPECT_EQ(error_of(R"({"type":"pong","id":1})"), ParseError::kMissingField);
}

TEST(VrProtocol, RejectsOutOfRangeAndNonFiniteNumbers) {
  EXPECT_EQ(error_of(with(R"("trigger":0.5)", R"("trigger":1.5)")), ParseError::kOutOfRange);
  EXPECT_EQ(error_of(with(R"("trigger":0.5)", R"("trigger":-0.1)")), ParseError::kOutOfRange);
  // A number beyond double range is already a JSON error for nlohmann::json.
  EXPECT_EQ(error_of(with(R"("trigger":0.5)", R"("trigger":1e400)")), ParseError::kBadJson);
  EXPECT_EQ(error_of(with(R"("p":[0.1,1.6,-0.2])", R"("p":[0.1,1e308,-0.2])")), ParseError::kOutOfRange);
  EXPECT_EQ(error_of(with(R"("t_sent_ms":1220.25)", R"("t_sent_ms":-1)")), ParseError::kOutOfRange);
  EXPECT_EQ(error_of(with(R"("buttons":17)", R"("buttons":4294967296)")), ParseError::kOutOfRange);
  EXPECT_EQ(error_of(with(R"("thumbstick":[0.5,-0.25])", R"("thumbstick":[0.5,-2])")), ParseError::kOutOfRange);
}

TEST(VrProtocol, RejectsQuaternionsThatAreNotUnit) {
  EXPECT_EQ(error_of(with(R"("q":[0,0.149438,0,0.988771])", R"("q":[0,0,0,0])")), ParseError::kBadQuaternion);
  EXPECT_EQ(error_of(with(R"("q":[0,0.149438,0,0.988771])", R"("q":[0,0,0,0.1])")), ParseError::kBadQuaternion);
  EXPECT_EQ(error_of(with(R"("q":[0,0.149438,0,0.988771])", R"("q":[0,0,0,3])")), ParseError::kOutOfRange);
}

TEST(VrProtocol, DeepNestingIsRejectedWithoutCrashing) {
  const std::string deep = std::string(60000, '[') + std::string(60000, ']');
  EXPECT_EQ(error_of(deep), ParseError::kNotObject);
  const std::string unbalanced = "{\"type\":\"frame\",\"x\":" + std::string(60000, '[');
  EXPECT_EQ(error_of(unbalanced), ParseError::kBadJson);
}

TEST(VrProtocol, EncodesPingAndError) {
  EXPECT_EQ(encode_ping(3, 1700000000123456789LL), R"({"type":"ping","id":3,"t_host_ns":1700000000123456789})");
  EXPECT_EQ(encode_error("bad_json", "not \"valid\" JSON"),
            R"({"detail":"not \"valid\" JSON","reason":"bad_json","type":"error"})");
  EXPECT_EQ(to_string(ParseError::kBadQuaternion), "bad_quaternion");
}

}  // namespace
}  // namespace egomi::capture
