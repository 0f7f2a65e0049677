// The service's online memory without DDS: frames and poses paired by stamp in either
// arrival order, each step's memory equal to index_episode() on the same stream (with NaN
// and missing poses), keyframe images that follow their frames through eviction and out
// of the window, no allocation per step, downscaling, bad images and the configuration.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <limits>
#include <new>
#include <random>

#include "services/config/config.hpp"
#include "services/math/ee_vector.hpp"
#include "sparks_svc/frame_store.hpp"
#include "sparks_svc/index_episode.hpp"
#include "sparks_svc/online_memory.hpp"
#include "sparks_svc/sparks_config.hpp"

// Counts heap allocations while g_counting is set (the whole binary's operator new; GCC
// warns about free() on what it inlines as new, which is exactly this replacement's pairing).
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
static std::atomic<bool> g_counting{false};
static std::atomic<uint64_t> g_allocations{0};

void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace egomi::sparks {
namespace {

constexpr int kW = 1280, kH = 720;
constexpr int64_t kDtNs = 33'333'333;

HeadView view(double yaw_rad, double pitch_rad = 0.4) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY())).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.1, 0.0, 1.45);
  return head_view(X);
}

ServiceConfig config(int L, int K) {
  ServiceConfig c;
  c.params.lookback_L = L;
  c.params.keyframes_K = K;
  return c;
}

// A head-camera frame whose every byte is `value`.
struct Frame {
  std::vector<uint8_t> bytes = std::vector<uint8_t>(static_cast<std::size_t>(kW) * kH * 3);
  void fill(uint8_t value) { std::fill(bytes.begin(), bytes.end(), value); }
};

// A head sweeping left and right and up and down with noise, with NaN poses (every 37th) and
// frames without any pose (every 53rd).
struct Stream {
  std::vector<HeadView> views;  // what the selector sees per frame
  std::vector<bool> has_pose;
};

Stream make_stream(int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> turn(0.0, 0.06);
  Stream s;
  for (int i = 0; i < n; ++i) {
    const double yaw = 1.5 * std::sin(0.05 * i) + turn(rng);
    const double pitch = 0.4 + 0.5 * std::sin(0.031 * i);
    const bool nan = i % 37 == 36, none = i % 53 == 52;
    s.has_pose.push_back(!none);
    s.views.push_back(nan || none ? HeadView::missing() : view(yaw, pitch));
    if (nan) s.views.back().forward_W.x() = std::numeric_limits<double>::quiet_NaN();
  }
  return s;
}

TEST(SparksOnline, EveryStepEqualsTheOfflineIndexAndKeyframeImagesFollowTheirFrames) {
  const uint32_t seed = 7;
  const int L = 40, K = 4, n = 600;
  const Stream stream = make_stream(n, seed);
  std::vector<std::vector<int64_t>> online;
  std::vector<int64_t> stamps;
  int image_mismatches = 0;
  OnlineMemory memory(config(L, K), [&](const OnlineMemory& m) {
    std::vector<int64_t> row(K, kEmptySlot);
    for (int i = 0; i < m.keyframe_count(); ++i) {
      const StoredFrame& f = m.keyframe(i);
      row[static_cast<std::size_t>(i)] = f.source_seq;
      image_mismatches += (f.pixels[0] != f.source_seq % 251 || f.width_px != 320 || f.height_px != 180) ? 1 : 0;
    }
    online.push_back(row);
    stamps.push_back(m.current().stamp_ns);
  });
  Frame frame;
  for (int i = 0; i < n; ++i) {
    const int64_t stamp = 1'000'000'000 + i * kDtNs;
    frame.fill(static_cast<uint8_t>(i % 251));
    const auto send_pose = [&] {
      if (stream.has_pose[static_cast<std::size_t>(i)]) memory.on_pose(stamp, stream.views[static_cast<std::size_t>(i)]);
    };
    if (i % 2 == 0) send_pose();  // both arrival orders
    ASSERT_TRUE(memory.on_frame(frame.bytes.data(), frame.bytes.size(), kW, kH, kW * 3, 0, stamp,
                                static_cast<uint32_t>(i), nullptr));
    if (i % 2 == 1) send_pose();
  }
  memory.flush();
  ASSERT_EQ(online.size(), static_cast<std::size_t>(n));
  const std::vector<int64_t> offline = index_episode(stream.views, config(L, K).params);
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(stamps[static_cast<std::size_t>(i)], 1'000'000'000 + i * kDtNs);
    for (int k = 0; k < K; ++k) {
      ASSERT_EQ(online[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)],
                offline[static_cast<std::size_t>(i * K + k)])
          << "seed " << seed << " step " << i << " slot " << k;
    }
  }
  EXPECT_EQ(image_mismatches, 0);
  EXPECT_EQ(memory.counters().non_finite_pose, static_cast<uint64_t>(n / 37));
  EXPECT_EQ(memory.counters().no_pose, static_cast<uint64_t>(n / 53));
  EXPECT_EQ(memory.selector().skipped_non_finite(), static_cast<uint64_t>(n / 37 + n / 53));
  EXPECT_GT(memory.counters().inserted, 3u * K) << "keyframes were evicted and replaced";
}

TEST(SparksOnline, AStepAllocatesNothing) {
  const Stream stream = make_stream(400, 11);
  uint64_t published = 0;
  OnlineMemory memory(config(100, 4), [&](const OnlineMemory& m) { published += static_cast<uint64_t>(m.keyframe_count()); });
  Frame frame;
  frame.fill(9);
  const auto run = [&](int from, int to) {
    for (int i = from; i < to; ++i) {
      const int64_t stamp = i * kDtNs;
      memory.on_pose(stamp, stream.views[static_cast<std::size_t>(i)]);
      memory.on_frame(frame.bytes.data(), frame.bytes.size(), kW, kH, kW * 3, 0, stamp, static_cast<uint32_t>(i), nullptr);
    }
  };
  run(0, 50);  // warm-up: nothing is allocated lazily either, but keep it outside
  g_allocations = 0;
  g_counting = true;
  run(50, 400);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0u);
  EXPECT_GT(published, 0u);
}

TEST(SparksOnline, AFrameWaitsForItsPoseAndIsSteppedWhenTheNextFrameComesWithoutOne) {
  int steps = 0;
  OnlineMemory memory(config(10, 2), [&](const OnlineMemory&) { ++steps; });
  Frame frame;
  memory.on_pose(0, view(0.0));
  ASSERT_TRUE(memory.on_frame(frame.bytes.data(), frame.bytes.size(), kW, kH, kW * 3, 0, 10 * kDtNs, 0, nullptr));
  EXPECT_EQ(steps, 0) << "no pose at or after the frame yet";
  memory.on_pose(10 * kDtNs + 1'000'000, view(0.1));
  EXPECT_EQ(steps, 1);
  ASSERT_TRUE(memory.on_frame(frame.bytes.data(), frame.bytes.size(), kW, kH, kW * 3, 0, 20 * kDtNs, 1, nullptr));
  EXPECT_EQ(steps, 1);
  ASSERT_TRUE(memory.on_frame(frame.bytes.data(), frame.bytes.size(), kW, kH, kW * 3, 0, 21 * kDtNs, 2, nullptr));
  EXPECT_EQ(steps, 2) << "the pending frame is stepped when the next one arrives";
  EXPECT_EQ(memory.counters().no_pose, 1u) << "frame 1 had no pose within max_pose_skew_s";
}

TEST(SparksOnline, MalformedImagesAreRejectedWithAReasonAndNotStepped) {
  int steps = 0;
  OnlineMemory memory(config(10, 2), [&](const OnlineMemory&) { ++steps; });
  memory.on_pose(100, view(0.0));
  std::vector<uint8_t> small(100);
  std::string error;
  EXPECT_FALSE(memory.on_frame(small.data(), small.size(), 64, 48, 64 * 3, 0, 0, 0, &error));
  EXPECT_NE(error.find("exceeds its 100 byte buffer"), std::string::npos) << error;
  EXPECT_FALSE(memory.on_frame(small.data(), small.size(), 4, 4, 12, 7, 0, 0, &error));
  EXPECT_NE(error.find("unknown pixel encoding 7"), std::string::npos) << error;
  EXPECT_FALSE(memory.on_frame(small.data(), small.size(), 4, 4, 8, 0, 0, 0, &error));
  EXPECT_NE(error.find("row stride"), std::string::npos) << error;
  EXPECT_FALSE(memory.on_frame(small.data(), small.size(), 0, 4, 8, 0, 0, 0, &error));
  EXPECT_EQ(memory.counters().bad_image, 4u);
  EXPECT_EQ(steps, 0);
}

TEST(SparksOnline, AFrameWhoseStampIsNotAfterThePreviousOneIsStaleAndNotAStep) {
  int steps = 0;
  OnlineMemory memory(config(10, 2), [&](const OnlineMemory&) { ++steps; });
  Frame frame;
  memory.on_pose(5 * kDtNs, view(0.0));
  std::string error;
  ASSERT_TRUE(memory.on_frame(frame.bytes.data(), frame.bytes.size(), kW, kH, kW * 3, 0, 5 * kDtNs, 0, &error));
  EXPECT_FALSE(memory.on_frame(frame.bytes.data(), frame.bytes.size(), kW, kH, kW * 3, 0, 5 * kDtNs, 0, &error));
  EXPECT_FALSE(memory.on_frame(frame.bytes.data(), frame.bytes.size(), kW, kH, kW * 3, 0, 4 * kDtNs, 1, &error));
  EXPECT_NE(error.find("not after the previous frame"), std::string::npos) << error;
  EXPECT_EQ(memory.counters().stale_frame, 2u);
  EXPECT_EQ(memory.counters().bad_image, 0u);
  EXPECT_EQ(steps, 1);
  EXPECT_EQ(memory.selector().steps(), 1);
}

TEST(SparksFrameStore, DownscalesByBoxAveragingIntoTheKeyframeBoxKeepingAspect) {
  int w = 0, h = 0;
  fit_size(1280, 720, 320, 240, &w, &h);
  EXPECT_EQ(w, 320);
  EXPECT_EQ(h, 180);
  fit_size(640, 480, 320, 240, &w, &h);
  EXPECT_EQ(w, 320);
  EXPECT_EQ(h, 240);
  fit_size(160, 120, 320, 240, &w, &h);  // never up
  EXPECT_EQ(w, 160);
  EXPECT_EQ(h, 120);
  FrameStore store(1, 320, 240);
  // 1280x720 BGR with column-block patterns: output pixel x averages 4 source columns.
  const int stride = kW * 3 + 16;  // padded rows
  std::vector<uint8_t> img(static_cast<std::size_t>(stride) * kH, 0);
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      uint8_t* p = img.data() + static_cast<std::size_t>(y) * stride + static_cast<std::size_t>(x) * 3;
      p[0] = static_cast<uint8_t>((x / 4) % 200);
      p[1] = static_cast<uint8_t>(x % 4 == 0 ? 100 : 0);  // mean 25
      p[2] = static_cast<uint8_t>(y / 4);
    }
  }
  std::string error;
  ASSERT_TRUE(store.store(0, img.data(), img.size(), kW, kH, static_cast<std::size_t>(stride), 1, &error)) << error;
  const StoredFrame& f = store[0];
  EXPECT_EQ(f.width_px, 320);
  EXPECT_EQ(f.height_px, 180);
  EXPECT_EQ(f.step_bytes, 960u);
  EXPECT_EQ(f.encoding, 1);
  for (int x : {0, 13, 199, 250, 319}) {
    const uint8_t* p = f.pixels.data() + 70 * 960 + x * 3;
    EXPECT_EQ(p[0], x % 200);
    EXPECT_EQ(p[1], 25);
    EXPECT_EQ(p[2], 70);
  }
}

TEST(SparksConfig, ReadsEveryKeyAndRejectsBadValuesByName) {
  const auto s = config::Section::from_string(
      "selection: {lookback_L: 50, keyframes_K: 6, fov_deg: 100, alpha: 0.3, delta_m: 0.2,\n"
      "            w_novelty: 2, w_recency: 0, w_smoothness: 1, smoothness_scale_rad: 0.05}\n"
      "rot6d_layout: rows\nmax_pose_skew_s: 0.01\nrate_hz: 60\n"
      "keyframe_max_width_px: 224\nkeyframe_max_height_px: 224\n",
      "test.yaml", "sparks_svc");
  const ServiceConfig c = read_service_config(s);
  s.finish();
  EXPECT_EQ(c.params.lookback_L, 50);
  EXPECT_EQ(c.params.keyframes_K, 6);
  EXPECT_NEAR(c.params.fov_rad, 100.0 * M_PI / 180.0, 1e-12);
  EXPECT_DOUBLE_EQ(c.params.alpha, 0.3);
  EXPECT_DOUBLE_EQ(c.params.w_novelty, 2.0);
  EXPECT_DOUBLE_EQ(c.params.smoothness_scale_rad, 0.05);
  EXPECT_EQ(c.layout, math::Rot6dLayout::kRows);
  EXPECT_EQ(c.keyframe_max_width_px, 224);
  const auto bad = config::Section::from_string("selection: {keyframes_K: 9}\n", "test.yaml", "sparks_svc");
  try {
    read_service_config(bad);
    FAIL() << "keyframes_K 9 accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sparks_svc.selection.keyframes_K"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace egomi::sparks
