// Benchmark `sparks`: the cost of one SPARKS step (KeyframeSelector::step, O(L * K)) for
// L = 50, 100, 200 with K = 4 on a head sweeping left, right, up and down (the memory fills
// and turns over; candidates are only the frames newer than the newest keyframe) and on a
// still head (the worst case: the whole window is scored every step), and of one full online step (downscale a 1280x720 frame into the ring,
// pair, select, copy a new keyframe), each next to copying one 1280x720x3 head frame
// (memcpy) measured in the same run: ratio = frame copy / step. Memory: the selector's ring
// and the online frame slots. Target (issue 9): <= 5 us per step at L = 100.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "sparks_svc/keyframe_selector.hpp"
#include "sparks_svc/online_memory.hpp"
#include "tests/bench/bench_options.hpp"
#include "tests/bench/bench_report.hpp"

namespace egomi::sparks {
namespace {

using Clock = std::chrono::steady_clock;

std::vector<HeadView> sweep(int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.02);
  std::vector<HeadView> views;
  for (int i = 0; i < n; ++i) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    const double yaw = 1.5 * std::sin(0.02 * i) + noise(rng);
    const double pitch = 0.4 + 0.4 * std::sin(0.013 * i) + noise(rng);
    X.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY())).toRotationMatrix();
    X.translation() = Eigen::Vector3d(0.1, 0.05 * std::sin(0.007 * i), 1.45);
    views.push_back(head_view(X));
  }
  return views;
}

// Median over `reps` batches of `batch` calls of f(i), in ns per call.
template <class F>
double median_ns(int reps, int batch, F&& f) {
  std::vector<double> per_call;
  int64_t i = 0;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = Clock::now();
    for (int b = 0; b < batch; ++b) f(i++);
    per_call.push_back(std::chrono::duration<double, std::nano>(Clock::now() - t0).count() / batch);
  }
  return bench::percentile(per_call, 0.5);
}

}  // namespace
}  // namespace egomi::sparks

int main(int argc, char** argv) {
  using namespace egomi::sparks;
  namespace bench = egomi::bench;
  CLI::App app("SPARKS per-step cost and memory");
  bench::BenchOptions options;
  bench::add_bench_options(app, options);
  CLI11_PARSE(app, argc, argv);
  const int reps = options.quick ? 15 : 101;
  const int batch = options.quick ? 200 : 1000;
  bench::BenchReport report("sparks");

  constexpr std::size_t kFrameBytes = 1280 * 720 * 3;
  std::vector<uint8_t> src(kFrameBytes), dst(kFrameBytes);
  for (std::size_t i = 0; i < kFrameBytes; ++i) src[i] = static_cast<uint8_t>(i * 31);
  const double copy_ns = median_ns(reps, options.quick ? 5 : 20, [&](int64_t i) {
    src[static_cast<std::size_t>(i) % kFrameBytes] ^= 1;
    std::memcpy(dst.data(), src.data(), kFrameBytes);
  });
  report.add(bench::BenchRow::measured("copy one 1280x720x3 head frame", "time", copy_ns / 1000.0, "us"));

  const std::vector<HeadView> views = sweep(20000, 5);
  for (const int L : {50, 100, 200}) {
    SparksParams p;
    p.lookback_L = L;
    p.keyframes_K = 4;
    KeyframeSelector selector(p);
    for (int i = 0; i < 2 * L; ++i) selector.step(views[static_cast<std::size_t>(i) % views.size()]);  // fill the window
    uint64_t inserted = 0;
    const double step_ns = median_ns(reps, batch, [&](int64_t i) {
      selector.step(views[static_cast<std::size_t>(i) % views.size()]);
      inserted += selector.last_inserted() >= 0 ? 1 : 0;
    });
    const std::string name = "select step L=" + std::to_string(L) + " K=4";
    bench::BenchRow row = bench::BenchRow::measured(name, "time", step_ns / 1000.0, "us")
                              .against("copy one 1280x720x3 head frame", copy_ns / 1000.0);
    if (L == 100) row = row.with_target("<= 5 us per step at L = 100", step_ns <= 5000.0);
    report.add(row);
    {  // worst case: a still head leaves the memory empty, so every step scores the whole window
      KeyframeSelector still(p);
      const HeadView v = views[0];
      for (int i = 0; i < 2 * L; ++i) still.step(v);
      const double still_ns = median_ns(reps, batch, [&](int64_t) { still.step(v); });
      bench::BenchRow worst = bench::BenchRow::measured(name + " still head (whole window)", "time", still_ns / 1000.0, "us")
                                  .against("copy one 1280x720x3 head frame", copy_ns / 1000.0);
      if (L == 100) worst = worst.with_target("<= 5 us per step at L = 100", still_ns <= 5000.0);
      report.add(worst);
    }
    report.add(bench::BenchRow::measured(name, "memory (selector)", static_cast<double>(selector.bytes_allocated()) / 1024.0, "KiB"));
    report.add(bench::BenchRow::measured(name, "keyframes entered per 1000 steps",
                                         1000.0 * static_cast<double>(inserted) / (static_cast<double>(reps) * batch), "count"));

    ServiceConfig c;
    c.params = p;
    OnlineMemory memory(c, nullptr);
    std::vector<uint8_t> frame(kFrameBytes, 77);
    const int64_t dt_ns = 33'333'333;
    const auto online_step = [&](int64_t i) {
      const int64_t stamp = i * dt_ns;
      memory.on_pose(stamp, views[static_cast<std::size_t>(i) % views.size()]);
      memory.on_frame(frame.data(), frame.size(), 1280, 720, 1280 * 3, 0, stamp, static_cast<uint32_t>(i), nullptr);
    };
    const double online_ns = median_ns(options.quick ? 5 : 21, options.quick ? 10 : 50, online_step);
    const std::string online = "online step L=" + std::to_string(L) + " (downscale 1280x720 + select)";
    report.add(bench::BenchRow::measured(online, "time", online_ns / 1000.0, "us")
                   .against("copy one 1280x720x3 head frame", copy_ns / 1000.0));
    report.add(bench::BenchRow::measured(online, "memory (frame slots)", static_cast<double>(memory.bytes_allocated()) / (1024.0 * 1024.0), "MiB"));
  }
  report.print_table();
  if (!options.json_path.empty()) report.write_json(options.json_path);
  return 0;
}
