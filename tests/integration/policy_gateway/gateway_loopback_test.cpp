// The gateway service end to end, as real processes over loopback DDS and websocket: the
// test publishes state/ee and camera/head from the synthetic demonstration on the 25 Hz
// grid, the replay server (nearest mode, 40 +- 20 ms) answers, and target/ee must follow
// the demonstration in absolute time. Malformed chunks publish nothing and are counted by
// reason on health; a killed and restarted server starves the gateway, then it reconnects.
// Observation assembly, against an in-process replay server that records every request:
// all three cameras and the SPARKS keyframes arrive resized-with-pad with their colours, the
// prompt from policy/prompt replaces the configured one, and inputs too far apart in time
// or too old are never sent (counted on health) until fresh ones come again.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <thread>

#include "egomi_msgs/EndEffector.h"
#include "egomi_msgs/Health.h"
#include "egomi_msgs/Image.h"
#include "egomi_msgs/Prompt.h"
#include "egomi_msgs/Sparks.h"
#include "policy_gateway/episode.hpp"
#include "policy_gateway/ndarray.hpp"
#include "policy_gateway/openpi_protocol.hpp"
#include "policy_gateway/replay_server.hpp"
#include "services/core/clock.hpp"
#include "services/dds/reader.hpp"
#include "services/dds/topics.hpp"
#include "services/dds/writer.hpp"
#include "tests/support/dds_harness.hpp"
#include "tests/support/process.hpp"

namespace egomi::gateway {
namespace {

using testing::DomainLease;
using testing::Process;
using testing::project_binary;
using testing::ShmSnapshot;
using testing::wait_until;
constexpr int64_t kDtNs = 40'000'000;

std::unique_ptr<Process> start_server(std::vector<std::string> extra, const std::string& port, std::string& bound) {
  std::vector<std::string> args = {"--port", port, "--mode", "nearest", "--log-level", "warn"};
  args.insert(args.end(), extra.begin(), extra.end());
  auto p = std::make_unique<Process>(project_binary("egomi_replay_server"), args);
  EXPECT_TRUE(p->wait_for_output("listening on ws://127.0.0.1:", 10.0)) << p->stderr_text();
  const std::string out = p->stdout_text();
  const std::size_t colon = out.rfind(':');
  bound = out.substr(colon + 1, out.find('\n', colon) - colon - 1);
  return p;
}

// Test side: publishes the demo on the grid, records target/ee and the gateway's health.
class Rig {
 public:
  explicit Rig(uint32_t domain)
      : participant_(dds::Participant::create(testing::localhost_options(domain, "rig"))),
        state_writer_(participant_, std::string(dds::topics::kStateEe), dds::QosProfile::kSensor),
        head_writer_(participant_, std::string(dds::topics::kCameraHead), dds::QosProfile::kImage),
        target_reader_(participant_, std::string(dds::topics::kTargetEe), dds::QosProfile::kCommand,
                       [this](const msg::EeTarget& t, const dds::SampleMeta&) {
                         const std::lock_guard lock(mutex_);
                         targets_.push_back(t);
                       }),
        health_reader_(participant_, std::string(dds::topics::kHealth), dds::QosProfile::kSensor,
                       [this](const msg::Health& h, const dds::SampleMeta&) {
                         if (h.service() != "policy_gateway") return;
                         const std::lock_guard lock(mutex_);
                         health_ = h;
                       }) {
    base_ns_ = (realtime_ns() / kDtNs + 1) * kDtNs;
    publisher_ = std::thread([this] { publish(); });
  }
  ~Rig() {
    stop_ = true;
    publisher_.join();
  }
  std::vector<msg::EeTarget> targets() {
    const std::lock_guard lock(mutex_);
    return targets_;
  }
  void clear_targets() {
    const std::lock_guard lock(mutex_);
    targets_.clear();
  }
  uint64_t counter(const std::string& reason) {
    const std::lock_guard lock(mutex_);
    for (const auto& e : health_.errors()) {
      if (e.reason() == reason) return e.count();
    }
    return 0;
  }
  std::optional<msg::LoopStats> loop(const std::string& name) {
    const std::lock_guard lock(mutex_);
    for (const auto& l : health_.loops()) {
      if (l.name() == name) return l;
    }
    return std::nullopt;
  }
  int64_t base_ns() const { return base_ns_; }
  const Episode& episode() const { return episode_; }

 private:
  // Frame n at stamp base + n * dt, for at most 40 s (bounded).
  void publish() {
    auto image = std::make_unique<msg::ImageHd>();
    image->width_px(64);
    image->height_px(48);
    image->step_bytes(64 * 3);
    image->encoding(msg::kPixelRgb8);
    for (std::size_t n = 0; n < 1000 && !stop_; ++n) {
      const int64_t stamp = base_ns_ + static_cast<int64_t>(n) * kDtNs;
      while (!stop_ && realtime_ns() < stamp) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      msg::EeState s;
      s.stamp_ns(stamp);
      s.seq(static_cast<uint32_t>(n));
      s.layout(msg::ROT6D_COLUMNS);
      const math::EeVector& v = episode_.frame(n % episode_.size());
      for (int k = 0; k < math::kEeDim; ++k) s.ee()[static_cast<std::size_t>(k)] = v[k];
      state_writer_.write(s);
      image->stamp_ns(stamp);
      image->seq(static_cast<uint32_t>(n));
      image->data()[0] = static_cast<uint8_t>(n);
      head_writer_.write(*image);
    }
  }

  Episode episode_ = Episode::synthetic();
  std::shared_ptr<dds::Participant> participant_;
  dds::Writer<msg::EeState> state_writer_;
  dds::Writer<msg::ImageHd> head_writer_;
  dds::Reader<msg::EeTarget> target_reader_;
  dds::Reader<msg::Health> health_reader_;
  std::mutex mutex_;
  std::vector<msg::EeTarget> targets_;
  msg::Health health_;
  int64_t base_ns_ = 0;
  std::atomic<bool> stop_{false};
  std::thread publisher_;
};

std::string write_config(const std::string& port, const std::string& extra = "") {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("egomi-gateway-test-" + std::to_string(getpid()) + ".yaml")).string();
  std::ofstream(path) << "policy_gateway:\n"
                         "  server:\n    url: ws://127.0.0.1:" << port << "\n"
                         "    receive_timeout_s: 0.5\n    connect_timeout_s: 0.5\n"
                         "    backoff_initial_s: 0.05\n    backoff_max_s: 0.2\n"
                         "  robot: {wait_for_home: []}\n"  // no drivers in this test: nothing to wait for
                         "  observation:\n    camera_keys: {head: cam_high, wrist_left: '', wrist_right: ''}\n"
                         "    max_skew_s: 0.05\n"
                      << extra;
  return path;
}

std::unique_ptr<Process> start_gateway(const DomainLease& domain, const std::string& config) {
  return std::make_unique<Process>(project_binary("egomi_policy_gateway"),
                                   std::vector<std::string>{"--config", config, "--domain", domain.str(), "--log-level", "warn"});
}

TEST(GatewayLoopbackTest, TargetsFollowTheDemonstrationInAbsoluteTimeUnderJitteredLatency) {
  const ShmSnapshot shm;
  const DomainLease domain;
  std::string port;
  auto server = start_server({"--latency-ms", "40", "--jitter-ms", "20", "--seed", "7"}, "0", port);
  const std::string config = write_config(port);
  {
    auto gateway = start_gateway(domain, config);
    Rig rig(domain.id());
    ASSERT_TRUE(wait_until([&] { return rig.targets().size() >= 75; }, 30.0)) << gateway->stderr_text();
    ASSERT_TRUE(wait_until([&] { return rig.counter("chunks_received") >= 20; }, 5.0));
    const auto targets = rig.targets();
    int ensembled = 0;
    for (const msg::EeTarget& t : targets) {
      EXPECT_EQ(t.stamp_ns() % kDtNs, 0) << "tick not on the 25 Hz grid";
      EXPECT_LE(t.observation_stamp_ns(), t.stamp_ns());
      if (t.contributing_chunks() == 0) continue;
      ensembled += t.contributing_chunks() > 1;
      const auto n = static_cast<std::size_t>((t.stamp_ns() - rig.base_ns()) / kDtNs);
      const math::EeVector& expected = rig.episode().frame(n % rig.episode().size());
      double err = 0.0;
      for (int k = 0; k < math::kEeDim; ++k) err = std::max(err, std::abs(t.ee()[static_cast<std::size_t>(k)] - expected[k]));
      EXPECT_LT(err, 1e-4) << "target for frame " << n << " is off by " << err;
    }
    EXPECT_GT(ensembled, 20) << "chunks should overlap";
    const auto inference = rig.loop("inference");
    ASSERT_TRUE(inference.has_value());
    EXPECT_GT(inference->latency_p50_ms(), 15.0);
    EXPECT_LT(inference->latency_p50_ms(), 120.0);
    EXPECT_EQ(gateway->terminate(10.0), 0) << gateway->stderr_text();
  }
  server->terminate(5.0);
  std::filesystem::remove(config);
  EXPECT_TRUE(shm.added().empty());
}

TEST(GatewayLoopbackTest, MalformedChunksPublishNothingAndAreCountedByReason) {
  const ShmSnapshot shm;
  const DomainLease domain;
  const std::pair<const char*, const char*> cases[] = {
      {"nan", "rejected_non_finite"},       {"wrong_shape", "rejected_wrong_shape"},
      {"wrong_dtype", "rejected_wrong_dtype"}, {"truncated", "rejected_truncated_msgpack"},
      {"string_keys", "rejected_string_keys"}, {"error_1011", "server_error"}};
  {
    Rig rig(domain.id());
    for (const auto& [fault, reason] : cases) {
      SCOPED_TRACE(fault);
      std::string port;
      auto server = start_server({"--latency-ms", "5", "--fault", fault}, "0", port);
      const std::string config = write_config(port);
      auto gateway = start_gateway(domain, config);
      EXPECT_TRUE(wait_until([&] { return rig.counter(reason) >= 2; }, 15.0)) << gateway->stderr_text();
      EXPECT_EQ(rig.counter("chunks_received"), 0U);
      EXPECT_TRUE(rig.targets().empty()) << "a target was published from a malformed chunk";
      EXPECT_EQ(gateway->terminate(10.0), 0);
      server->terminate(5.0);
      std::filesystem::remove(config);
      rig.clear_targets();
    }
  }
  EXPECT_TRUE(shm.added().empty());
}

TEST(GatewayLoopbackTest, StarvesWhenTheServerIsKilledAndRecoversWhenItRestarts) {
  const ShmSnapshot shm;
  const DomainLease domain;
  std::string port;
  auto server = start_server({"--latency-ms", "20", "--jitter-ms", "5"}, "0", port);
  const std::string config = write_config(port, "  ensemble:\n    hold_after_s: 0.3\n");
  {
    auto gateway = start_gateway(domain, config);
    Rig rig(domain.id());
    ASSERT_TRUE(wait_until([&] { return rig.counter("chunks_received") >= 5; }, 30.0)) << gateway->stderr_text();
    server->kill();
    server.reset();
    // The chunks in hand cover 40 steps (1.6 s); then the gateway starves and holds.
    EXPECT_TRUE(wait_until([&] { return rig.counter("hold_ticks") >= 3; }, 10.0));
    EXPECT_GT(rig.counter("starved_ticks"), 0U);
    const uint64_t before = rig.counter("chunks_received");
    std::string same;
    server = start_server({"--latency-ms", "20"}, port, same);
    EXPECT_TRUE(wait_until([&] { return rig.counter("reconnects") >= 1 && rig.counter("chunks_received") > before + 3; }, 15.0))
        << gateway->stderr_text();
    rig.clear_targets();
    EXPECT_TRUE(wait_until([&] {
      const auto t = rig.targets();
      return !t.empty() && t.back().contributing_chunks() > 0;
    }, 5.0));
    EXPECT_EQ(gateway->terminate(10.0), 0);
  }
  server->terminate(5.0);
  std::filesystem::remove(config);
  EXPECT_TRUE(shm.added().empty());
}

// ---- Observation assembly ------------------------------------------------------------

struct Rgb {
  uint8_t r, g, b;
};

// One request as the server decoded it: the prompt and every image (dtype, shape, bytes).
struct SeenRequest {
  std::string prompt;
  bool has_prompt = false;
  struct Image {
    DType dtype = DType::kUint8;
    std::vector<int64_t> shape;
    std::vector<uint8_t> bytes;
  };
  std::map<std::string, Image> images;
};

// Pixel (x, y) of a (3, 224, 224) CHW image.
Rgb chw_pixel(const SeenRequest::Image& im, int x_px, int y_px) {
  const auto at = [&](int c) { return im.bytes[static_cast<std::size_t>((c * 224 + y_px) * 224 + x_px)]; };
  return {at(0), at(1), at(2)};
}

// The replay server in this process (nearest mode, 5 ms), recording what it was sent: the
// last request in full, and the prompt and head-centre colour of every request (bounded).
class RecordingServer {
 public:
  RecordingServer() : server_(options(), Episode::synthetic()) {
    server_.on_request([this](std::string_view request) { record(request); });
    port_ = server_.listen();
    thread_ = std::thread([this] { server_.run([this] { return stop_.load(); }); });
  }
  ~RecordingServer() {
    stop_ = true;
    thread_.join();
  }
  std::string port() const { return std::to_string(port_); }
  std::size_t count() {
    const std::lock_guard lock(mutex_);
    return prompts_.size();
  }
  SeenRequest last() {
    const std::lock_guard lock(mutex_);
    return last_;
  }
  std::vector<std::string> prompts() {
    const std::lock_guard lock(mutex_);
    return prompts_;
  }
  std::vector<std::optional<Rgb>> head_centres() {
    const std::lock_guard lock(mutex_);
    return head_centres_;
  }

 private:
  static ReplayOptions options() {
    ReplayOptions o;
    o.port = 0;
    o.mode = ReplayMode::kNearest;
    o.latency_ms = 5.0;
    o.jitter_ms = 0.0;
    return o;
  }
  void record(std::string_view request) {
    SeenRequest r;
    std::size_t offset = 0;
    const auto h = msgpack::unpack(request.data(), request.size(), offset, nullptr, nullptr,
                                   network_unpack_limit(request.size()));
    const msgpack::object& root = h.get();
    if (root.type != msgpack::type::MAP) return;
    for (uint32_t i = 0; i < root.via.map.size; ++i) {
      const auto& kv = root.via.map.ptr[i];
      if (kv.key.type != msgpack::type::STR) continue;
      const std::string key(kv.key.via.str.ptr, kv.key.via.str.size);
      if (key == "prompt" && kv.val.type == msgpack::type::STR) {
        r.prompt.assign(kv.val.via.str.ptr, kv.val.via.str.size);
        r.has_prompt = true;
      } else if (key == "images" && kv.val.type == msgpack::type::MAP) {
        for (uint32_t j = 0; j < kv.val.via.map.size; ++j) {
          const auto& im = kv.val.via.map.ptr[j];
          NdArrayRef a;
          if (im.key.type != msgpack::type::STR || parse_ndarray(im.val, a) != NdArrayError::kNone) continue;
          r.images[std::string(im.key.via.str.ptr, im.key.via.str.size)] =
              SeenRequest::Image{a.dtype, a.shape, std::vector<uint8_t>(a.data, a.data + a.size_bytes)};
        }
      }
    }
    std::optional<Rgb> head;
    const auto it = r.images.find("cam_high");
    if (it != r.images.end() && it->second.bytes.size() == 3U * 224 * 224) head = chw_pixel(it->second, 112, 112);
    const std::lock_guard lock(mutex_);
    if (prompts_.size() >= 5000) return;  // bounded
    prompts_.push_back(r.has_prompt ? r.prompt : "(no prompt)");
    head_centres_.push_back(head);
    last_ = std::move(r);
  }

  ReplayServer server_;
  uint16_t port_ = 0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::mutex mutex_;
  SeenRequest last_;
  std::vector<std::string> prompts_;
  std::vector<std::optional<Rgb>> head_centres_;
};

// Solid-colour frames. Head 64x36 (16:9) RGB8, wrists 80x60 (4:3), the right one BGR8,
// three keyframes 40x30 oldest first (the gateway takes the newest two).
constexpr Rgb kWristLeft{10, 220, 40};
constexpr Rgb kWristRight{250, 6, 5};
constexpr Rgb kKeyframes[] = {{1, 2, 3}, {90, 100, 110}, {180, 170, 160}};

template <typename Image>
void fill(Image& img, int width_px, int height_px, Rgb c, bool bgr) {
  img.width_px(static_cast<uint16_t>(width_px));
  img.height_px(static_cast<uint16_t>(height_px));
  img.step_bytes(static_cast<uint32_t>(width_px * 3));
  img.encoding(bgr ? msg::kPixelBgr8 : msg::kPixelRgb8);
  for (int p = 0; p < width_px * height_px; ++p) {
    img.data()[static_cast<std::size_t>(3 * p)] = bgr ? c.b : c.r;
    img.data()[static_cast<std::size_t>(3 * p + 1)] = c.g;
    img.data()[static_cast<std::size_t>(3 * p + 2)] = bgr ? c.r : c.b;
  }
}

// Publishes state/ee (episode frame 0), the three cameras and sparks/keyframes at 10 Hz.
// Images are stamped state stamp + image_offset_ns, everything shifted by age_ns into the
// past; the head colour is settable, so a request tells which phase its image came from.
class InputRig {
 public:
  explicit InputRig(uint32_t domain, Rgb head = {200, 30, 60}, int64_t image_offset_ns = 0, int64_t age_ns = 0,
                    uint8_t keyframe_count = 3)
      : participant_(dds::Participant::create(testing::localhost_options(domain, "input-rig"))),
        state_writer_(participant_, std::string(dds::topics::kStateEe), dds::QosProfile::kSensor),
        head_writer_(participant_, std::string(dds::topics::kCameraHead), dds::QosProfile::kImage),
        left_writer_(participant_, std::string(dds::topics::kCameraWristLeft), dds::QosProfile::kImage),
        right_writer_(participant_, std::string(dds::topics::kCameraWristRight), dds::QosProfile::kImage),
        keyframe_writer_(participant_, std::string(dds::topics::kSparksKeyframes), dds::QosProfile::kImage),
        prompt_writer_(participant_, std::string(dds::topics::kPrompt), dds::QosProfile::kLatched),
        health_reader_(participant_, std::string(dds::topics::kHealth), dds::QosProfile::kSensor,
                       [this](const msg::Health& h, const dds::SampleMeta&) {
                         if (h.service() != "policy_gateway") return;
                         const std::lock_guard lock(mutex_);
                         health_ = h;
                       }),
        head_(head),
        image_offset_ns_(image_offset_ns),
        age_ns_(age_ns),
        keyframe_count_(keyframe_count) {
    publisher_ = std::thread([this] { publish(); });
  }
  ~InputRig() {
    stop_ = true;
    publisher_.join();
  }
  void set_phase(Rgb head, int64_t image_offset_ns, int64_t age_ns) {
    const std::lock_guard lock(mutex_);
    head_ = head;
    image_offset_ns_ = image_offset_ns;
    age_ns_ = age_ns;
  }
  void set_prompt(const std::string& text) {
    msg::Prompt p;
    p.stamp_ns(realtime_ns());
    p.seq(1);
    p.text(text);
    EXPECT_TRUE(prompt_writer_.write(p));
  }
  uint64_t counter(const std::string& reason) {
    const std::lock_guard lock(mutex_);
    for (const auto& e : health_.errors()) {
      if (e.reason() == reason) return e.count();
    }
    return 0;
  }

 private:
  // At most 60 s of frames (bounded).
  void publish() {
    auto head = std::make_unique<msg::ImageHd>();
    auto left = std::make_unique<msg::ImageVga>();
    auto right = std::make_unique<msg::ImageVga>();
    auto keyframes = std::make_unique<msg::KeyframeSet>();
    fill(*left, 80, 60, kWristLeft, false);
    fill(*right, 80, 60, kWristRight, true);
    keyframes->count(keyframe_count_);
    for (std::size_t k = 0; k < 3; ++k) fill(keyframes->frames()[k], 40, 30, kKeyframes[k], false);
    const Episode episode = Episode::synthetic();
    constexpr int64_t kPeriodNs = 100'000'000;
    int64_t next_ns = realtime_ns();
    for (uint32_t n = 0; n < 600 && !stop_; ++n) {
      while (!stop_ && realtime_ns() < next_ns) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      next_ns += kPeriodNs;
      Rgb colour;
      int64_t offset_ns = 0;
      int64_t age_ns = 0;
      {
        const std::lock_guard lock(mutex_);
        colour = head_;
        offset_ns = image_offset_ns_;
        age_ns = age_ns_;
      }
      const int64_t stamp = realtime_ns() - age_ns;
      fill(*head, 64, 36, colour, false);
      head->stamp_ns(stamp + offset_ns);
      head->seq(n);
      left->stamp_ns(stamp + offset_ns);
      left->seq(n);
      right->stamp_ns(stamp + offset_ns);
      right->seq(n);
      keyframes->stamp_ns(stamp);
      keyframes->seq(n);
      for (std::size_t k = 0; k < 3; ++k) keyframes->frames()[k].stamp_ns(stamp - 1'000'000'000 + static_cast<int64_t>(k));
      head_writer_.write(*head);
      left_writer_.write(*left);
      right_writer_.write(*right);
      keyframe_writer_.write(*keyframes);
      msg::EeState s;
      s.stamp_ns(stamp);
      s.seq(n);
      s.layout(msg::ROT6D_COLUMNS);
      for (int k = 0; k < math::kEeDim; ++k) s.ee()[static_cast<std::size_t>(k)] = episode.frame(0)[k];
      state_writer_.write(s);  // last: the state completes the step
    }
  }

  std::shared_ptr<dds::Participant> participant_;
  dds::Writer<msg::EeState> state_writer_;
  dds::Writer<msg::ImageHd> head_writer_;
  dds::Writer<msg::ImageVga> left_writer_;
  dds::Writer<msg::ImageVga> right_writer_;
  dds::Writer<msg::KeyframeSet> keyframe_writer_;
  dds::Writer<msg::Prompt> prompt_writer_;
  dds::Reader<msg::Health> health_reader_;
  std::mutex mutex_;
  msg::Health health_;
  Rgb head_;
  int64_t image_offset_ns_;
  int64_t age_ns_;
  uint8_t keyframe_count_;
  std::atomic<bool> stop_{false};
  std::thread publisher_;
};

std::string write_assembly_config(const std::string& port) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("egomi-gateway-assembly-" + std::to_string(getpid()) + ".yaml")).string();
  std::ofstream(path) << "policy_gateway:\n"
                         "  server:\n    url: ws://127.0.0.1:" << port << "\n"
                         "    receive_timeout_s: 0.5\n    connect_timeout_s: 0.5\n"
                         "    backoff_initial_s: 0.05\n    backoff_max_s: 0.2\n"
                         "  robot: {wait_for_home: []}\n"  // no drivers in this test: nothing to wait for
                         "  observation:\n"
                         "    camera_keys: {head: cam_high, wrist_left: cam_left_wrist, wrist_right: cam_right_wrist}\n"
                         "    keyframe_keys: [keyframe_0, keyframe_1]\n"
                         "    image_layout: chw\n"
                         "    prompt: default prompt\n"
                         "    max_skew_s: 0.05\n    max_age_s: 0.5\n"
                         "  inference:\n    max_rate_hz: 10\n";
  return path;
}

void expect_colour(const Rgb& got, const Rgb& want, const std::string& what) {
  EXPECT_NEAR(got.r, want.r, 1) << what;
  EXPECT_NEAR(got.g, want.g, 1) << what;
  EXPECT_NEAR(got.b, want.b, 1) << what;
}

TEST(GatewayLoopbackTest, ObservationCarriesEveryCameraAndKeyframeResizedWithPad) {
  const ShmSnapshot shm;
  const DomainLease domain;
  RecordingServer server;
  const std::string config = write_assembly_config(server.port());
  {
    auto gateway = start_gateway(domain, config);
    const Rgb head{200, 30, 60};
    InputRig rig(domain.id(), head);
    ASSERT_TRUE(wait_until([&] { return server.count() >= 3; }, 30.0)) << gateway->stderr_text();
    const SeenRequest r = server.last();
    const std::vector<int64_t> chw{3, 224, 224};
    ASSERT_EQ(r.images.size(), 5U);
    for (const char* key : {"cam_high", "cam_left_wrist", "cam_right_wrist", "keyframe_0", "keyframe_1"}) {
      SCOPED_TRACE(key);
      ASSERT_EQ(r.images.count(key), 1U);
      const auto& im = r.images.at(key);
      EXPECT_EQ(im.dtype, DType::kUint8);
      EXPECT_EQ(im.shape, chw);
      ASSERT_EQ(im.bytes.size(), 3U * 224 * 224);
    }
    // Head 64x36 -> 224x126, centred: rows 49..174 are the frame, above and below black.
    expect_colour(chw_pixel(r.images.at("cam_high"), 112, 112), head, "head centre");
    expect_colour(chw_pixel(r.images.at("cam_high"), 3, 52), head, "head near the left edge");
    expect_colour(chw_pixel(r.images.at("cam_high"), 112, 10), {0, 0, 0}, "head top pad");
    expect_colour(chw_pixel(r.images.at("cam_high"), 112, 214), {0, 0, 0}, "head bottom pad");
    // 4:3 frames -> 224x168, rows 28..195 are the frame.
    const std::pair<const char*, Rgb> four_three[] = {
        {"cam_left_wrist", kWristLeft}, {"cam_right_wrist", kWristRight},  // right: BGR8 -> RGB
        {"keyframe_0", kKeyframes[1]}, {"keyframe_1", kKeyframes[2]}};    // the newest two
    for (const auto& [key, colour] : four_three) {
      SCOPED_TRACE(key);
      expect_colour(chw_pixel(r.images.at(key), 112, 112), colour, "centre");
      expect_colour(chw_pixel(r.images.at(key), 220, 31), colour, "near the top right of the frame");
      expect_colour(chw_pixel(r.images.at(key), 112, 10), {0, 0, 0}, "top pad");
      expect_colour(chw_pixel(r.images.at(key), 112, 214), {0, 0, 0}, "bottom pad");
    }
    EXPECT_EQ(gateway->terminate(10.0), 0) << gateway->stderr_text();
  }
  std::filesystem::remove(config);
  EXPECT_TRUE(shm.added().empty());
}

TEST(GatewayLoopbackTest, FewerKeyframesThanSlotsAreSentWithBlackImagesInTheEmptySlots) {
  // A still head keeps SPARKS' memory short; the policy still gets an observation, with the
  // empty slots black as in training (-1 in observation.sparks_keyframes).
  const ShmSnapshot shm;
  const DomainLease domain;
  RecordingServer server;
  const std::string config = write_assembly_config(server.port());
  {
    auto gateway = start_gateway(domain, config);
    InputRig rig(domain.id(), {200, 30, 60}, 0, 0, 1);
    ASSERT_TRUE(wait_until([&] { return server.count() >= 3; }, 30.0)) << gateway->stderr_text();
    const SeenRequest r = server.last();
    ASSERT_EQ(r.images.count("keyframe_0"), 1U);
    ASSERT_EQ(r.images.count("keyframe_1"), 1U);
    expect_colour(chw_pixel(r.images.at("keyframe_0"), 112, 112), kKeyframes[0], "the one keyframe, oldest slot");
    ASSERT_EQ(r.images.at("keyframe_1").bytes.size(), 3U * 224 * 224);
    expect_colour(chw_pixel(r.images.at("keyframe_1"), 112, 112), {0, 0, 0}, "the empty slot");
    EXPECT_EQ(gateway->terminate(10.0), 0) << gateway->stderr_text();
  }
  std::filesystem::remove(config);
  EXPECT_TRUE(shm.added().empty());
}

TEST(GatewayLoopbackTest, PromptFromTheTopicReplacesTheConfiguredOne) {
  const ShmSnapshot shm;
  const DomainLease domain;
  RecordingServer server;
  const std::string config = write_assembly_config(server.port());
  {
    auto gateway = start_gateway(domain, config);
    InputRig rig(domain.id());
    ASSERT_TRUE(wait_until([&] { return server.count() >= 2; }, 30.0)) << gateway->stderr_text();
    for (const std::string& p : server.prompts()) {
      EXPECT_EQ(p, "default prompt") << "before any policy/prompt the configured prompt is sent";
    }
    rig.set_prompt("pick up the can");
    ASSERT_TRUE(wait_until([&] { return server.prompts().back() == "pick up the can"; }, 10.0));
    const std::size_t switched = server.count();
    ASSERT_TRUE(wait_until([&] { return server.count() >= switched + 3; }, 10.0));
    const auto prompts = server.prompts();
    for (std::size_t i = switched; i < prompts.size(); ++i) EXPECT_EQ(prompts[i], "pick up the can");
    rig.set_prompt("put it down");  // the latest prompt wins
    EXPECT_TRUE(wait_until([&] { return server.prompts().back() == "put it down"; }, 10.0));
    EXPECT_EQ(gateway->terminate(10.0), 0) << gateway->stderr_text();
  }
  std::filesystem::remove(config);
  EXPECT_TRUE(shm.added().empty());
}

TEST(GatewayLoopbackTest, SkewedOrStaleInputsAreNotSentAndAreCounted) {
  const ShmSnapshot shm;
  const DomainLease domain;
  RecordingServer server;
  const std::string config = write_assembly_config(server.port());
  {
    auto gateway = start_gateway(domain, config);
    // Images 0.2 s behind the state (limit 0.05 s): nothing may be sent.
    InputRig rig(domain.id(), {255, 0, 0}, -200'000'000, 0);
    ASSERT_TRUE(wait_until([&] { return rig.counter("skewed_observation") >= 5; }, 30.0)) << gateway->stderr_text();
    EXPECT_EQ(server.count(), 0U) << "an observation with skewed inputs was sent";
    // Everything consistent but 1 s old (limit 0.5 s): still nothing.
    rig.set_phase({0, 255, 0}, 0, 1'000'000'000);
    ASSERT_TRUE(wait_until([&] { return rig.counter("stale_observation") >= 5; }, 30.0)) << gateway->stderr_text();
    EXPECT_EQ(server.count(), 0U) << "an observation with stale inputs was sent";
    // Fresh inputs: observations flow again, and only with the fresh frames.
    const Rgb fresh{0, 0, 255};
    rig.set_phase(fresh, 0, 0);
    ASSERT_TRUE(wait_until([&] { return server.count() >= 3; }, 15.0)) << gateway->stderr_text();
    for (const std::optional<Rgb>& centre : server.head_centres()) {
      ASSERT_TRUE(centre.has_value());
      expect_colour(*centre, fresh, "only fresh frames are sent");
    }
    EXPECT_TRUE(wait_until([&] { return rig.counter("chunks_received") >= 1; }, 5.0));
    EXPECT_EQ(gateway->terminate(10.0), 0) << gateway->stderr_text();
  }
  std::filesystem::remove(config);
  EXPECT_TRUE(shm.added().empty());
}

}  // namespace
}  // namespace egomi::gateway
