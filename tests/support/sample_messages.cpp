// Deterministic fills of every message type from a seed.
#include "tests/support/sample_messages.hpp"

#include <cstring>

namespace egomi::testing {

namespace {

// A reproducible sequence of distinct values from a seed (splitmix64).
class Filler {
 public:
  explicit Filler(uint32_t seed) : state_(0x9E3779B97F4A7C15ULL * (seed + 1)) {}
  uint64_t u64() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  double f64() { return static_cast<double>(u64() % 2000001) / 1000.0 - 1000.0; }
  float f32() { return static_cast<float>(f64()); }
  uint8_t u8() { return static_cast<uint8_t>(u64()); }
  int64_t stamp() { return static_cast<int64_t>(u64() >> 2); }
  std::string text(std::size_t n) {
    std::string s;
    for (std::size_t i = 0; i < n; ++i) s.push_back(static_cast<char>('a' + u64() % 26));
    return s;
  }
  msg::Pose pose() {
    msg::Pose p;
    p.position_m().x(f64());
    p.position_m().y(f64());
    p.position_m().z(f64());
    p.orientation().x(f64());
    p.orientation().y(f64());
    p.orientation().z(f64());
    p.orientation().w(f64());
    return p;
  }
  template <std::size_t N>
  void bytes(std::array<uint8_t, N>& a) {
    // Word-wise for speed: images are megabytes.
    for (std::size_t i = 0; i + 8 <= N; i += 8) {
      const uint64_t v = u64();
      std::memcpy(&a[i], &v, 8);
    }
    for (std::size_t i = N - N % 8; i < N; ++i) a[i] = u8();
  }

 private:
  uint64_t state_;
};

template <class Img>
Img make_image(uint32_t seed, uint16_t w, uint16_t h) {
  Filler f(seed);
  Img img;
  img.stamp_ns(f.stamp());
  img.seq(static_cast<uint32_t>(f.u64()));
  img.width_px(w);
  img.height_px(h);
  img.step_bytes(static_cast<uint32_t>(w) * 3);
  img.encoding(msg::kPixelBgr8);
  f.bytes(img.data());
  return img;
}

}  // namespace

template <>
msg::EeState make_sample(uint32_t seed) {
  Filler f(seed);
  msg::EeState m;
  m.stamp_ns(f.stamp());
  m.seq(static_cast<uint32_t>(f.u64()));
  m.layout(msg::ROT6D_ROWS);
  for (auto& v : m.ee()) v = f.f64();
  return m;
}

template <>
msg::EeTarget make_sample(uint32_t seed) {
  Filler f(seed);
  msg::EeTarget m;
  m.stamp_ns(f.stamp());
  m.observation_stamp_ns(f.stamp());
  m.seq(static_cast<uint32_t>(f.u64()));
  m.layout(msg::ROT6D_COLUMNS);
  m.contributing_chunks(static_cast<uint16_t>(f.u64()));
  for (auto& v : m.ee()) v = f.f64();
  return m;
}

template <>
msg::JointState make_sample(uint32_t seed) {
  Filler f(seed);
  msg::JointState m;
  m.stamp_ns(f.stamp());
  m.seq(static_cast<uint32_t>(f.u64()));
  m.driver_state(msg::LIFECYCLE_ERROR);
  m.count(7);
  for (auto& v : m.position_rad()) v = f.f64();
  for (auto& v : m.velocity_rad_s()) v = f.f64();
  for (auto& v : m.effort_Nm()) v = f.f64();
  for (auto& v : m.temperature_mosfet_C()) v = f.f32();
  for (auto& v : m.temperature_rotor_C()) v = f.f32();
  for (auto& v : m.motor_state()) v = f.u8();
  return m;
}

template <>
msg::JointCommand make_sample(uint32_t seed) {
  Filler f(seed);
  msg::JointCommand m;
  m.stamp_ns(f.stamp());
  m.seq(static_cast<uint32_t>(f.u64()));
  m.count(6);
  for (auto& v : m.position_rad()) v = f.f64();
  for (auto& v : m.velocity_rad_s()) v = f.f64();
  for (auto& v : m.effort_Nm()) v = f.f64();
  m.use_gains(true);
  for (auto& v : m.kp_Nm_per_rad()) v = f.f64();
  for (auto& v : m.kd_Nm_s_per_rad()) v = f.f64();
  return m;
}

template <>
msg::GripperCommand make_sample(uint32_t seed) {
  Filler f(seed);
  msg::GripperCommand m;
  m.stamp_ns(f.stamp());
  m.seq(static_cast<uint32_t>(f.u64()));
  m.closure(f.f32());
  m.speed(f.f32());
  m.force(f.f32());
  m.reactivate(true);
  return m;
}

template <>
msg::GripperState make_sample(uint32_t seed) {
  Filler f(seed);
  msg::GripperState m;
  m.stamp_ns(f.stamp());
  m.seq(static_cast<uint32_t>(f.u64()));
  m.driver_state(msg::LIFECYCLE_ACTIVE);
  m.activated(true);
  m.closure(f.f32());
  m.position_raw(f.u8());
  m.requested_raw(f.u8());
  m.current_A(f.f32());
  m.object(msg::GRIPPER_CONTACT_CLOSING);
  m.fault_code(f.u8());
  m.fault_code_kflt(f.u8());
  m.fault_name(f.text(32));
  return m;
}

template <>
msg::VrFrame make_sample(uint32_t seed) {
  Filler f(seed);
  msg::VrFrame m;
  m.stamp_ns(f.stamp());
  m.display_time_ns(f.stamp());
  m.clock_offset_ns(-f.stamp());
  m.seq(static_cast<uint32_t>(f.u64()));
  m.head_tracked(true);
  m.X_VH(f.pose());
  for (msg::VrController* c : {&m.left(), &m.right()}) {
    c->tracked(true);
    c->X_VG(f.pose());
    c->trigger(f.f32());
    c->squeeze(f.f32());
    c->buttons(static_cast<uint32_t>(f.u64()));
    c->thumbstick()[0] = f.f32();
    c->thumbstick()[1] = f.f32();
  }
  return m;
}

template <>
msg::ImageVga make_sample(uint32_t seed) {
  return make_image<msg::ImageVga>(seed, 640, 480);
}

template <>
msg::ImageHd make_sample(uint32_t seed) {
  return make_image<msg::ImageHd>(seed, 1280, 720);
}

template <>
msg::KeyframeSet make_sample(uint32_t seed) {
  Filler f(seed);
  msg::KeyframeSet m;
  m.stamp_ns(f.stamp());
  m.seq(static_cast<uint32_t>(f.u64()));
  m.count(msg::kMaxKeyframes);
  for (auto& k : m.frames()) {
    k.stamp_ns(f.stamp());
    k.source_seq(static_cast<uint32_t>(f.u64()));
    k.X_WC(f.pose());
    k.score(f.f32());
    k.width_px(320);
    k.height_px(240);
    k.step_bytes(960);
    k.encoding(msg::kPixelRgb8);
    f.bytes(k.data());
  }
  return m;
}

template <>
msg::Health make_sample(uint32_t seed) {
  Filler f(seed);
  msg::Health m;
  m.stamp_ns(f.stamp());
  m.seq(static_cast<uint32_t>(f.u64()));
  m.service(f.text(48));
  m.host(f.text(64));
  m.pid(static_cast<int32_t>(f.u64() % 100000));
  m.state(msg::LIFECYCLE_INACTIVE);
  m.uptime_s(f.f64());
  for (int i = 0; i < 8; ++i) {
    msg::LoopStats l;
    l.name(f.text(32));
    l.rate_hz(f.f32());
    l.target_rate_hz(f.f32());
    l.latency_p50_ms(f.f32());
    l.latency_p99_ms(f.f32());
    l.latency_max_ms(f.f32());
    l.iterations(f.u64());
    l.overruns(f.u64());
    m.loops().push_back(l);
  }
  for (int i = 0; i < 64; ++i) {
    msg::ErrorCounter c;
    c.reason(f.text(48));
    c.count(f.u64());
    m.errors().push_back(c);
  }
  m.message(f.text(160));
  return m;
}

template <>
msg::EStop make_sample(uint32_t seed) {
  Filler f(seed);
  msg::EStop m;
  m.stamp_ns(f.stamp());
  m.seq(static_cast<uint32_t>(f.u64()));
  m.engaged(true);
  m.source(f.text(48));
  m.reason(f.text(128));
  return m;
}

template <>
msg::Prompt make_sample(uint32_t seed) {
  Filler f(seed);
  msg::Prompt m;
  m.stamp_ns(f.stamp());
  m.seq(static_cast<uint32_t>(f.u64()));
  m.text(f.text(1024));
  return m;
}

template <>
msg::DriverReset make_sample(uint32_t seed) {
  Filler f(seed);
  msg::DriverReset m;
  m.stamp_ns(f.stamp());
  m.seq(static_cast<uint32_t>(f.u64()));
  m.target(f.text(32));
  m.source(f.text(48));
  m.reason(f.text(128));
  return m;
}

template <>
msg::RecorderCommand make_sample(uint32_t seed) {
  Filler f(seed);
  msg::RecorderCommand m;
  m.stamp_ns(f.stamp());
  m.seq(static_cast<uint32_t>(f.u64()));
  m.command(f.text(16));
  m.prompt(f.text(1024));
  m.source(f.text(48));
  return m;
}

}  // namespace egomi::testing
