// The page <-> server wire protocol of the VR pose stream (capture_svc/vr/README.md):
// JSON text frames over a websocket. Pure encode/decode, no I/O; thread-safe.
//
// Page -> server:
//   frame  {type, seq, t_display_ms, t_sent_ms, space, head, left, right}   every XR frame
//   pong   {type, id, t_page_ms}                                            answer to a ping
//   hello  {type, ...}  and  session {type, state, ...}                     informational
// Server -> page:
//   ping   {type, id, t_host_ns}             clock-offset probe (the page echoes id only:
//                                            t_host_ns exceeds a JS number's 53-bit mantissa)
//   error  {type, reason, detail}            a rejected message (the connection stays open)
//
// Poses are as WebXR gives them: OpenXR convention (x right, y up, -z forward), metres,
// quaternion (x, y, z, w), in the session's reference space ('local-floor' or 'local').
// Page times (t_*_ms) are DOMHighResTimeStamps of the page's performance clock.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

namespace egomi::capture {

/// A pose in the page's reference space, OpenXR convention: p in metres, q = (x, y, z, w)
/// (unit up to rounding; the parser rejects norms outside [0.5, 2]).
struct XrPose {
  std::array<double, 3> p{0.0, 0.0, 0.0};
  std::array<double, 4> q{0.0, 0.0, 0.0, 1.0};
};

/// One controller (input source of that handedness) as the page saw it this frame.
struct XrController {
  bool tracked = false;          // the grip pose is valid this frame
  XrPose X_SG;                   // grip pose in the reference space S (when tracked)
  bool has_gamepad = false;      // false: trigger, squeeze, buttons, thumbstick unknown
  double trigger = 0.0;          // buttons[0].value, 0 .. 1
  double squeeze = 0.0;          // buttons[1].value, 0 .. 1
  uint32_t buttons = 0;          // bit i = buttons[i].pressed (i < 32)
  std::array<double, 2> thumbstick{0.0, 0.0};  // WebXR axes[2], axes[3]: x right, y DOWN/back
};

/// One XR frame from the page.
struct PageFrame {
  uint64_t seq = 0;              // the page's frame counter (+1 per XR frame, sent or not)
  double t_display_ms = 0.0;     // XRFrame.predictedDisplayTime, page clock
  double t_sent_ms = 0.0;        // performance.now() when the message was sent
  std::string space;             // reference space name, e.g. "local-floor"
  bool head_tracked = false;
  XrPose X_SH;                   // viewer (headset) pose in S (when head_tracked)
  std::optional<XrController> left;   // absent: no left input source this frame
  std::optional<XrController> right;
};

/// The page's answer to a ping: the ping's id and the page's time on receipt.
struct PagePong {
  uint32_t id = 0;               // the ping's id, echoed
  double t_page_ms = 0.0;        // performance.now() when the page handled the ping
};

/// hello / session messages: logged, not interpreted.
struct PageInfo {
  std::string type;              // "hello" or "session"
  std::string text;              // the message, compact JSON
};

using PageMessage = std::variant<PageFrame, PagePong, PageInfo>;

enum class ParseError {
  kNone,
  kBadJson,        // not JSON
  kNotObject,      // JSON, but not an object
  kUnknownType,    // "type" missing, not a string, or not one we know
  kMissingField,   // a required field is absent
  kWrongType,      // a field has the wrong JSON type or array length
  kOutOfRange,     // a non-finite or out-of-range number (trigger outside [0, 1], ...)
  kBadQuaternion,  // quaternion norm outside [0.5, 2]
};

/// "bad_json", "not_object", ...: the health counter suffix and the error reply's reason.
std::string_view to_string(ParseError error);

struct ParseResult {
  std::optional<PageMessage> message;  // set exactly when error == kNone
  ParseError error = ParseError::kNone;
  std::string detail;                  // names the field, for logs and the error reply
};

/// Parses one text frame from the page. Never throws.
ParseResult parse_page_message(std::string_view text);

/// {"type":"ping","id":I,"t_host_ns":N}
std::string encode_ping(uint32_t id, int64_t t_host_ns);

/// {"type":"error","reason":R,"detail":D} (D is escaped).
std::string encode_error(std::string_view reason, std::string_view detail);

}  // namespace egomi::capture
