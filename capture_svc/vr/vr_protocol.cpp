// The VR page wire protocol: see vr_protocol.hpp.
#include "capture_svc/vr/vr_protocol.hpp"

#include <nlohmann/json.hpp>

#include <cmath>

namespace egomi::capture {
namespace {

using Json = nlohmann::json;

// A field error: the reason and the dotted field name.
struct Failure {
  ParseError error;
  std::string detail;
};

// Largest integer a JavaScript number holds exactly.
constexpr double kMaxSafeInteger = 9007199254740991.0;

class Fields {
 public:
  Fields(const Json& object, std::string prefix) : object_(object), prefix_(std::move(prefix)) {}

  const Json* find(const char* key) const {
    const auto it = object_.find(key);
    return it == object_.end() ? nullptr : &*it;
  }
  const Json& need(const char* key) const {
    const Json* v = find(key);
    if (v == nullptr || v->is_null()) throw Failure{ParseError::kMissingField, name(key)};
    return *v;
  }
  double number(const char* key, double lo, double hi) const { return number_of(need(key), key, lo, hi); }
  double number_of(const Json& v, const char* key, double lo, double hi) const {
    if (!v.is_number()) throw Failure{ParseError::kWrongType, name(key) + " must be a number"};
    const double x = v.get<double>();
    if (!std::isfinite(x) || x < lo || x > hi) {
      throw Failure{ParseError::kOutOfRange, name(key) + " out of range"};
    }
    return x;
  }
  bool boolean(const char* key) const {
    const Json& v = need(key);
    if (!v.is_boolean()) throw Failure{ParseError::kWrongType, name(key) + " must be a boolean"};
    return v.get<bool>();
  }
  template <std::size_t N>
  std::array<double, N> vector(const char* key, double lo, double hi) const {
    const Json& v = need(key);
    if (!v.is_array() || v.size() != N) {
      throw Failure{ParseError::kWrongType, name(key) + " must be an array of " + std::to_string(N) + " numbers"};
    }
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i) out[i] = number_of(v[i], key, lo, hi);
    return out;
  }
  std::string name(const char* key) const { return prefix_.empty() ? key : prefix_ + "." + key; }

 private:
  const Json& object_;
  std::string prefix_;
};

// Positions beyond 1 km are not a tracked headset: rejected as out of range.
constexpr double kMaxPosition_m = 1000.0;

XrPose parse_pose(const Fields& f) {
  XrPose pose;
  pose.p = f.vector<3>("p", -kMaxPosition_m, kMaxPosition_m);
  pose.q = f.vector<4>("q", -2.0, 2.0);
  const double norm = std::sqrt(pose.q[0] * pose.q[0] + pose.q[1] * pose.q[1] + pose.q[2] * pose.q[2] +
                                pose.q[3] * pose.q[3]);
  if (norm < 0.5 || norm > 2.0) throw Failure{ParseError::kBadQuaternion, f.name("q") + " is not a unit quaternion"};
  return pose;
}

std::optional<XrController> parse_controller(const Json& object, const char* side) {
  const auto it = object.find(side);
  if (it == object.end() || it->is_null()) return std::nullopt;
  if (!it->is_object()) throw Failure{ParseError::kWrongType, std::string(side) + " must be an object or null"};
  const Fields f(*it, side);
  XrController c;
  c.tracked = f.boolean("tracked");
  if (c.tracked) c.X_SG = parse_pose(f);
  const Json* gamepad = f.find("gamepad");
  if (gamepad != nullptr && !gamepad->is_null()) {
    if (!gamepad->is_object()) throw Failure{ParseError::kWrongType, f.name("gamepad") + " must be an object"};
    const Fields g(*gamepad, f.name("gamepad"));
    c.has_gamepad = true;
    c.trigger = g.number("trigger", 0.0, 1.0);
    c.squeeze = g.number("squeeze", 0.0, 1.0);
    c.buttons = static_cast<uint32_t>(g.number("buttons", 0.0, 4294967295.0));
    c.thumbstick = g.vector<2>("thumbstick", -1.0, 1.0);
  }
  return c;
}

PageFrame parse_frame(const Json& j) {
  const Fields f(j, "");
  PageFrame frame;
  const Json& seq = f.need("seq");
  if (!seq.is_number_unsigned() || seq.get<double>() > kMaxSafeInteger) {
    throw Failure{ParseError::kWrongType, "seq must be a non-negative integer"};
  }
  frame.seq = seq.get<uint64_t>();
  frame.t_display_ms = f.number("t_display_ms", 0.0, 1e15);
  frame.t_sent_ms = f.number("t_sent_ms", 0.0, 1e15);
  const Json& space = f.need("space");
  if (!space.is_string()) throw Failure{ParseError::kWrongType, "space must be a string"};
  frame.space = space.get<std::string>();
  const Json& head = f.need("head");
  if (!head.is_object()) throw Failure{ParseError::kWrongType, "head must be an object"};
  const Fields h(head, "head");
  frame.head_tracked = h.boolean("tracked");
  if (frame.head_tracked) frame.X_SH = parse_pose(h);
  frame.left = parse_controller(j, "left");
  frame.right = parse_controller(j, "right");
  return frame;
}

PagePong parse_pong(const Json& j) {
  const Fields f(j, "");
  const Json& id = f.need("id");
  if (!id.is_number_unsigned() || id.get<uint64_t>() > 0xFFFFFFFFULL) {
    throw Failure{ParseError::kWrongType, "id must be an unsigned 32-bit integer"};
  }
  PagePong pong;
  pong.id = static_cast<uint32_t>(id.get<uint64_t>());
  pong.t_page_ms = f.number("t_page_ms", 0.0, 1e15);
  return pong;
}

}  // namespace

std::string_view to_string(ParseError error) {
  switch (error) {
    case ParseError::kNone: return "none";
    case ParseError::kBadJson: return "bad_json";
    case ParseError::kNotObject: return "not_object";
    case ParseError::kUnknownType: return "unknown_type";
    case ParseError::kMissingField: return "missing_field";
    case ParseError::kWrongType: return "wrong_type";
    case ParseError::kOutOfRange: return "out_of_range";
    case ParseError::kBadQuaternion: return "bad_quaternion";
  }
  return "unknown";
}

ParseResult parse_page_message(std::string_view text) {
  ParseResult r;
  const Json j = Json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) {
    r.error = ParseError::kBadJson;
    r.detail = "not valid JSON";
    return r;
  }
  if (!j.is_object()) {
    r.error = ParseError::kNotObject;
    r.detail = "a message must be a JSON object";
    return r;
  }
  const auto type = j.find("type");
  if (type == j.end() || !type->is_string()) {
    r.error = ParseError::kUnknownType;
    r.detail = "no string 'type'";
    return r;
  }
  const std::string& t = type->get_ref<const std::string&>();
  try {
    if (t == "frame") {
      r.message = parse_frame(j);
    } else if (t == "pong") {
      r.message = parse_pong(j);
    } else if (t == "hello" || t == "session") {
      r.message = PageInfo{t, j.dump(-1, ' ', false, Json::error_handler_t::replace)};
    } else {
      r.error = ParseError::kUnknownType;
      r.detail = "unknown type (frame, pong, hello, session)";
    }
  } catch (const Failure& failure) {
    r.message.reset();
    r.error = failure.error;
    r.detail = failure.detail;
  }
  return r;
}

std::string encode_ping(uint32_t id, int64_t t_host_ns) {
  return "{\"type\":\"ping\",\"id\":" + std::to_string(id) + ",\"t_host_ns\":" + std::to_string(t_host_ns) + "}";
}

std::string encode_error(std::string_view reason, std::string_view detail) {
  Json j = {{"type", "error"}, {"reason", std::string(reason)}, {"detail", std::string(detail)}};
  return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

}  // namespace egomi::capture
