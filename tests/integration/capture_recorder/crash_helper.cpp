// egomi_recorder_crash_helper (test only): records synthetic episodes through
// EpisodeRecorder in real time, as a recorder process would, so that the integration test
// can kill -9 it mid-episode. Usage: egomi_recorder_crash_helper OUTPUT_DIR
// COMPLETE_EPISODES EPISODE_S. Records COMPLETE_EPISODES episodes of EPISODE_S seconds
// (printing "crash-helper complete <path>" after each), then starts one more ("crash-helper
// started <path>") and records until it is killed (or 120 s pass, a bound for a test that
// forgot it). Logging is at warn so that stdout carries only these markers.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include <spdlog/spdlog.h>

#include "capture_svc/recorder/episode_recorder.hpp"
#include "services/core/clock.hpp"

namespace {

namespace rec = egomi::recorder;

constexpr int kW = 160;
constexpr int kH = 120;

void record_for(rec::EpisodeRecorder& r, double seconds) {
  std::vector<uint8_t> px(static_cast<std::size_t>(kW * kH * 3));
  const int64_t t0 = egomi::monotonic_ns();
  int64_t next = t0;
  uint32_t tick = 0;
  while (egomi::monotonic_ns() - t0 < egomi::s_to_ns(seconds)) {
    const int64_t stamp = egomi::realtime_ns();
    rec::VrSample v;
    v.stamp_ns = stamp;
    v.seq = tick;
    v.right.trigger = static_cast<float>(tick % 90) / 90.0F;
    r.add_vr(v);
    if (tick % 3 == 0) {  // cameras at 30 fps, poses at 90 Hz
      for (std::size_t i = 0; i < px.size(); ++i) px[i] = static_cast<uint8_t>(i + tick);
      rec::FrameView f{px.data(), kW, kH, kW * 3, rec::PixelFormat::kRgb8, stamp};
      r.add_frame("head", f);
      r.add_frame("wrist_left", f);
      rec::GripperSample g;
      g.stamp_ns = stamp;
      g.seq = tick;
      r.add_gripper(rec::Side::kLeft, g);
      r.add_gripper(rec::Side::kRight, g);
      rec::EeSample e;
      e.stamp_ns = stamp;
      e.seq = tick;
      r.add_ee(e);
    }
    ++tick;
    next += 11'111'111;
    std::this_thread::sleep_for(std::chrono::nanoseconds(next - egomi::monotonic_ns()));
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s OUTPUT_DIR COMPLETE_EPISODES EPISODE_S\n", argv[0]);
    return 2;
  }
  spdlog::set_level(spdlog::level::warn);  // stdout carries the markers the test waits for
  rec::RecorderOptions o;
  o.output_dir = argv[1];
  o.cameras = {{"head", 30.0, 0, 0}, {"wrist_left", 30.0, 0, 0}};
  o.flush_period_s = 0.1;
  const int complete = std::atoi(argv[2]);
  const double episode_s = std::atof(argv[3]);
  try {
    rec::EpisodeRecorder r(o);
    for (int i = 0; i < complete; ++i) {
      rec::EpisodeMeta meta;
      meta.task_prompt = "crash test " + std::to_string(i);
      r.start(meta);
      record_for(r, episode_s);
      const rec::StopResult s = r.stop();
      if (!s.complete) {
        std::fprintf(stderr, "episode failed: %s\n", s.error.c_str());
        return 1;
      }
      std::printf("crash-helper complete %s\n", s.path.c_str());
      std::fflush(stdout);
    }
    rec::EpisodeMeta meta;
    meta.task_prompt = "killed mid-episode";
    const std::string path = r.start(meta);
    std::printf("crash-helper started %s\n", path.c_str());
    std::fflush(stdout);
    record_for(r, 120.0);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "crash helper: %s\n", e.what());
    return 1;
  }
  return 0;
}
