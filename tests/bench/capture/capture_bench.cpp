// Benchmark `capture`: three 640x480 cameras at 30 fps plus VR poses at 90 Hz (grippers
// and the 29-D state at 30 Hz) fed in real time to EpisodeRecorder with libx264 veryfast,
// for 60 s (--quick: 3 s). Reports the process CPU (CPU time / wall time, in cores),
// dropped frames (target: none on 2 cores), the disk rate, and checks the episode reads
// back intact. Baseline in the same run: the same frames written raw (RGB, no encoding)
// from the same real-time producer, for up to 10 s (rates are per second).
#include <sys/resource.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdlib>

#include <filesystem>
#include <iostream>
#include <thread>
#include <vector>

#include "capture_svc/recorder/episode_check.hpp"
#include "capture_svc/recorder/episode_recorder.hpp"
#include "capture_svc/recorder/file_writer.hpp"
#include "services/core/clock.hpp"
#include "tests/bench/bench_options.hpp"
#include "tests/bench/bench_report.hpp"

namespace {

namespace rec = egomi::recorder;
namespace fs = std::filesystem;

constexpr int kW = 640;
constexpr int kH = 480;
constexpr int kCameras = 3;
constexpr int kPatterns = 30;
const char* const kNames[kCameras] = {"head", "wrist_left", "wrist_right"};

double process_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

// A second of moving texture: gradients and a moving block, so the encoder has real work.
std::vector<std::vector<uint8_t>> make_patterns() {
  std::vector<std::vector<uint8_t>> out(kPatterns);
  for (int n = 0; n < kPatterns; ++n) {
    auto& px = out[static_cast<std::size_t>(n)];
    px.resize(static_cast<std::size_t>(kW * kH * 3));
    uint32_t noise = 12345;
    for (int y = 0; y < kH; ++y) {
      for (int x = 0; x < kW; ++x) {
        noise = noise * 1664525U + 1013904223U;
        uint8_t* p = px.data() + (static_cast<std::size_t>(y) * kW + static_cast<std::size_t>(x)) * 3;
        const bool block = std::abs(x - 100 - n * 12) < 60 && std::abs(y - 240) < 60;
        p[0] = block ? 240 : static_cast<uint8_t>(x / 3 + n * 2 + (noise >> 29));
        p[1] = block ? 40 : static_cast<uint8_t>(y / 2 + (noise >> 28));
        p[2] = static_cast<uint8_t>((x + y) / 5 + n);
      }
    }
  }
  return out;
}

struct Run {
  double wall_s = 0.0;
  double cpu_s = 0.0;
  uint64_t bytes = 0;
  uint64_t frames_offered = 0;
};

// Calls on_tick(tick, stamp_ns) at 90 Hz on an absolute schedule for duration_s.
template <class F>
Run real_time(double duration_s, F&& on_tick) {
  Run r;
  const double cpu0 = process_cpu_s();
  const int64_t t0 = egomi::monotonic_ns();
  const auto ticks = static_cast<uint64_t>(duration_s * 90.0);
  for (uint64_t tick = 0; tick < ticks; ++tick) {
    const int64_t due = t0 + static_cast<int64_t>(tick) * 11'111'111;
    const int64_t wait = due - egomi::monotonic_ns();
    if (wait > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(wait));
    on_tick(tick, egomi::realtime_ns());
  }
  r.wall_s = egomi::ns_to_s(egomi::monotonic_ns() - t0);
  r.cpu_s = process_cpu_s() - cpu0;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Benchmark capture: 3 cameras 640x480@30 + poses@90 Hz into the raw episode recorder", "capture");
  egomi::bench::BenchOptions options;
  egomi::bench::add_bench_options(app, options);
  double duration_s = 60.0;
  app.add_option("--duration", duration_s, "seconds of recording (default 60, --quick 3)");
  CLI11_PARSE(app, argc, argv);
  if (options.quick) duration_s = 3.0;
  const double baseline_s = std::min(duration_s, 10.0);

  const fs::path dir = fs::temp_directory_path() / ("egomi-bench-capture-" + std::to_string(getpid()));
  fs::create_directories(dir);
  const auto patterns = make_patterns();
  int status = 0;
  egomi::bench::BenchReport report("capture");
  try {
    // The recorder.
    rec::RecorderOptions o;
    o.output_dir = (dir / "episodes").string();
    for (const char* name : kNames) o.cameras.push_back({name, 30.0, kW, kH});
    rec::EpisodeRecorder recorder(o);
    rec::EpisodeMeta meta;
    meta.task_prompt = "benchmark";
    recorder.start(meta);
    uint64_t offered = 0;
    Run run = real_time(duration_s, [&](uint64_t tick, int64_t stamp) {
      rec::VrSample v;
      v.stamp_ns = stamp;
      v.seq = static_cast<uint32_t>(tick);
      recorder.add_vr(v);
      if (tick % 3 != 0) return;
      for (int c = 0; c < kCameras; ++c) {
        const auto& px = patterns[(tick / 3 + static_cast<uint64_t>(c) * 7) % kPatterns];
        recorder.add_frame(kNames[c], rec::FrameView{px.data(), kW, kH, kW * 3, rec::PixelFormat::kRgb8, stamp});
        ++offered;
      }
      rec::GripperSample g;
      g.stamp_ns = stamp;
      recorder.add_gripper(rec::Side::kLeft, g);
      recorder.add_gripper(rec::Side::kRight, g);
      rec::EeSample e;
      e.stamp_ns = stamp;
      recorder.add_ee(e);
    });
    const double cpu_before_stop = process_cpu_s();
    const int64_t stop0 = egomi::monotonic_ns();
    const rec::StopResult result = recorder.stop();
    const double stop_s = egomi::ns_to_s(egomi::monotonic_ns() - stop0);
    run.cpu_s += process_cpu_s() - cpu_before_stop;
    run.wall_s += stop_s;
    uint64_t dropped = 0;
    uint64_t encoded = 0;
    for (const auto& [name, k] : result.last.cameras) {
      dropped += k.dropped;
      encoded += k.encoded;
    }
    const rec::EpisodeCheck check = rec::check_episode(result.path);

    // Baseline: the same frames, raw, from the same producer.
    fs::create_directories(dir / "raw");
    std::vector<rec::FileWriter> raw;
    for (const char* name : kNames) raw.push_back(rec::FileWriter::create((dir / "raw" / (std::string(name) + ".rgb")).string(), nullptr));
    Run base = real_time(baseline_s, [&](uint64_t tick, int64_t) {
      if (tick % 3 != 0) return;
      for (int c = 0; c < kCameras; ++c) {
        const auto& px = patterns[(tick / 3 + static_cast<uint64_t>(c) * 7) % kPatterns];
        raw[static_cast<std::size_t>(c)].append(px.data(), px.size());
      }
    });
    for (auto& w : raw) {
      w.flush();
      base.bytes += w.bytes_written();
      w.close();
    }
    fs::remove_all(dir / "raw");

    using egomi::bench::BenchRow;
    const std::string label = "3x640x480@30 + poses@90Hz, x264 veryfast, " + std::to_string(static_cast<int>(duration_s)) + " s";
    const std::string base_label = "raw RGB write of the same frames";
    const double cores = run.cpu_s / run.wall_s;
    const double base_cores = base.cpu_s / base.wall_s;
    const double mb_s = static_cast<double>(result.last.bytes) / 1e6 / run.wall_s;
    const double base_mb_s = static_cast<double>(base.bytes) / 1e6 / base.wall_s;
    report.add(BenchRow::measured(label, "CPU (process CPU / wall)", cores, "cores").against(base_label, base_cores));
    report.add(BenchRow::measured(label, "dropped frames", static_cast<double>(dropped), "frames")
                   .with_target("0 dropped on 2 cores", dropped == 0));
    report.add(BenchRow::measured(label, "disk rate", mb_s, "MB/s").against(base_label, base_mb_s));
    report.add(BenchRow::measured(label, "frames encoded", static_cast<double>(encoded), "frames"));
    report.add(BenchRow::measured(label, "frames offered", static_cast<double>(offered), "frames"));
    report.add(BenchRow::measured(label, "vr rows", static_cast<double>(result.last.streams.vr_rows), "rows"));
    report.add(BenchRow::measured(label, "stop (drain + fsync + rename)", stop_s * 1e3, "ms"));
    report.print_table();
    if (!options.json_path.empty()) report.write_json(options.json_path);
    if (!result.complete || !check.intact || encoded == 0) {
      std::cerr << "capture: episode not intact: " << result.error
                << (check.problems.empty() ? "" : " " + check.problems.front()) << "\n";
      status = 1;
    }
  } catch (const std::exception& e) {
    std::cerr << "capture: " << e.what() << "\n";
    status = 1;
  }
  fs::remove_all(dir);
  return status;
}
