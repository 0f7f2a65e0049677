// Benchmark `convert`: one episode of three 640x480 cameras at 30 fps (60 s; --quick: 3 s)
// turned into LeRobot v2.1 dataset videos by write_dataset_video, for each path:
//   - remux (identity mapping, H.264 packets copied), against a plain copy of the file;
//   - H.264 (libx264 veryfast, crf 23, g 2) and AV1 (libsvtav1 preset 12, crf 30, g 2) with
//     a resampled mapping (a repeated and a skipped frame every 5 s, as camera jitter
//     gives), against the bare encoder: the same rows' frames already decoded in memory,
//     fed straight to the same DatasetEncoder settings.
// The cameras run one after another; each video uses one encoder thread plus the
// pipeline's decoder thread (2 cores); per camera the bare and pipeline runs alternate
// which goes first (the machine is shared). "x real time" is episode seconds (all three
// cameras) per wall second. The source videos (a noisy moving scene, x264 as
// the recorder writes them) are made first, outside the timed part, and every output is
// checked with check_dataset_video. Targets: pipeline wall time <= 1.15x the bare
// encoder's; remux >= 20x real time.
#include <sys/resource.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <thread>
#include <vector>

#include "capture_svc/lerobot_video/dataset_encoder.hpp"
#include "capture_svc/lerobot_video/dataset_video.hpp"
#include "capture_svc/lerobot_video/source_decoder.hpp"
#include "capture_svc/lerobot_video/video_check.hpp"
#include "capture_svc/recorder/file_writer.hpp"
#include "capture_svc/recorder/video_encoder.hpp"
#include "tests/bench/bench_options.hpp"
#include "tests/bench/bench_report.hpp"

namespace {

namespace lv = egomi::lerobot_video;
namespace rec = egomi::recorder;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr int kW = 640;
constexpr int kH = 480;
constexpr int kFps = 30;
constexpr int kCameras = 3;
const char* const kNames[kCameras] = {"head", "wrist_left", "wrist_right"};

double since_s(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double process_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

// Frame n of camera c: a drifting texture, per-pixel noise that changes every frame and
// three moving rectangles, so that no encoder finds it trivially compressible.
void scene(std::vector<uint8_t>& px, int c, int n) {
  uint32_t noise = 2166136261U ^ static_cast<uint32_t>(c * 7919 + n * 104729);
  for (int y = 0; y < kH; ++y) {
    uint8_t* row = px.data() + static_cast<std::size_t>(y) * kW * 3;
    for (int x = 0; x < kW; ++x) {
      noise ^= noise << 13;
      noise ^= noise >> 17;
      noise ^= noise << 5;
      const int grain = static_cast<int>(noise & 15U);
      const int u = x + 2 * n + c * 40;
      const int v = y + n;
      row[x * 3 + 0] = static_cast<uint8_t>(((u ^ v) & 63) + 64 + grain);
      row[x * 3 + 1] = static_cast<uint8_t>(((u / 4) & 127) + 32 + grain);
      row[x * 3 + 2] = static_cast<uint8_t>(((v * 3) & 127) + 48 + grain);
    }
  }
  for (int k = 0; k < 3; ++k) {
    const int cx = (100 + k * 180 + n * (3 + k * 2) + c * 50) % (kW + 120) - 60;
    const int cy = (120 + k * 110 + n * (2 + k)) % (kH + 80) - 40;
    for (int y = std::max(0, cy - 40); y < std::min(kH, cy + 40); ++y) {
      for (int x = std::max(0, cx - 50); x < std::min(kW, cx + 50); ++x) {
        uint8_t* p =
            px.data() + (static_cast<std::size_t>(y) * kW + static_cast<std::size_t>(x)) * 3;
        p[0] = static_cast<uint8_t>(200 - k * 70);
        p[1] = static_cast<uint8_t>(60 + k * 80 + (x & 7));
        p[2] = static_cast<uint8_t>(40 + k * 60);
      }
    }
  }
}

// The raw episode's camera video, as the recorder writes it (x264 veryfast, crf 23, 1 s GOP).
void make_source(const std::string& path, int c, int frames) {
  rec::VideoEncoder enc(rec::FileWriter::create(path, nullptr), kW, kH, kFps,
                        rec::EncoderOptions{});
  std::vector<uint8_t> px(static_cast<std::size_t>(kW) * kH * 3);
  for (int n = 0; n < frames; ++n) {
    scene(px, c, n);
    if (!enc.encode(px.data(), kW * 3, rec::PixelFormat::kRgb8, int64_t{n} * (90000 / kFps))) {
      throw std::runtime_error("source " + path + ": " + enc.error());
    }
  }
  if (!enc.finish()) throw std::runtime_error("source " + path + ": " + enc.error());
}

// Identity except, every 5 s, one frame shown twice and the next one skipped.
std::vector<int64_t> resampled(int frames) {
  std::vector<int64_t> m;
  for (int64_t j = 0; j < frames; ++j) {
    if (j % 150 == 76) continue;
    m.push_back(j);
    if (j % 150 == 75) m.push_back(j);
  }
  return m;
}

std::vector<int64_t> identity(int frames) {
  std::vector<int64_t> m(static_cast<std::size_t>(frames));
  for (int i = 0; i < frames; ++i) m[static_cast<std::size_t>(i)] = i;
  return m;
}

std::vector<lv::FramePtr> decode_all(const std::string& path) {
  lv::SourceDecoder dec;
  if (!dec.open(path)) throw std::runtime_error(dec.error());
  std::vector<lv::FramePtr> frames;
  for (;;) {
    lv::FramePtr f = lv::make_frame();
    const int got = dec.next(f.get());
    if (got < 0) throw std::runtime_error(dec.error());
    if (got == 0) break;
    frames.push_back(std::move(f));
  }
  return frames;
}

struct Timed {
  double wall_s = 0.0;
  double cpu_s = 0.0;
  double decode_s = 0.0;  // the pipeline's decoder thread, busy
  int64_t frames = 0;
  uint64_t bytes = 0;
  void add(const Timed& o) {
    wall_s += o.wall_s;
    decode_s += o.decode_s;
    cpu_s += o.cpu_s;
    frames += o.frames;
    bytes += o.bytes;
  }
};

void check_output(const std::string& path, int64_t frames, const std::string& codec) {
  const lv::VideoCheck c = lv::check_dataset_video(path, frames, kFps, codec);
  if (!c.ok) throw std::runtime_error("output check: " + c.error);
}

Timed run_pipeline(const std::string& src, const std::vector<int64_t>& map, const std::string& out,
                   const lv::VideoOutputOptions& o, bool expect_remux, const std::string& codec) {
  const double cpu0 = process_cpu_s();
  const auto t0 = Clock::now();
  const lv::VideoResult r = lv::write_dataset_video(src, map, kFps, out, o);
  Timed t{since_s(t0), process_cpu_s() - cpu0, r.decode_s, r.frames_written, 0};
  if (!r.ok) throw std::runtime_error("write_dataset_video: " + r.error);
  if (r.remuxed != expect_remux)
    throw std::runtime_error("unexpected path (remuxed " + std::to_string(r.remuxed) + ")");
  t.bytes = fs::file_size(out);
  check_output(out, static_cast<int64_t>(map.size()), codec);
  return t;
}

Timed run_bare(const std::vector<lv::FramePtr>& frames, const std::vector<int64_t>& map,
               const std::string& out, const lv::VideoOutputOptions& o) {
  const double cpu0 = process_cpu_s();
  const auto t0 = Clock::now();
  lv::DatasetEncoder enc;
  bool ok = enc.open(out, kW, kH, kFps, o);
  for (std::size_t i = 0; ok && i < map.size(); ++i)
    ok = enc.encode(*frames[static_cast<std::size_t>(map[i])], static_cast<int64_t>(i));
  ok = enc.finish() && ok;
  Timed t{since_s(t0), process_cpu_s() - cpu0, 0.0, static_cast<int64_t>(map.size()), 0};
  if (!ok) throw std::runtime_error("bare encoder: " + enc.error());
  t.bytes = fs::file_size(out);
  return t;
}

Timed run_copy(const std::string& src, const std::string& out) {
  const double cpu0 = process_cpu_s();
  const auto t0 = Clock::now();
  fs::copy_file(src, out, fs::copy_options::overwrite_existing);
  return Timed{since_s(t0), process_cpu_s() - cpu0, 0.0, 0, fs::file_size(out)};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "Benchmark convert: 3 cameras 640x480@30 of a raw episode into LeRobot dataset videos",
      "convert");
  egomi::bench::BenchOptions options;
  egomi::bench::add_bench_options(app, options);
  double duration_s = 60.0;
  app.add_option("--duration", duration_s, "episode length in seconds (default 60, --quick 3)");
  CLI11_PARSE(app, argc, argv);
  if (options.quick) duration_s = 3.0;
  const int frames = std::max(1, static_cast<int>(duration_s * kFps));

  std::string tmpl = (fs::temp_directory_path() / "egomi-bench-convert-XXXXXX").string();
  if (::mkdtemp(tmpl.data()) == nullptr) {
    std::cerr << "convert: mkdtemp failed\n";
    return 1;
  }
  const fs::path dir = tmpl;
  int status = 0;
  egomi::bench::BenchReport report("convert");
  try {
    // Sources, untimed: the three cameras in parallel.
    std::vector<std::string> sources;
    for (const char* name : kNames)
      sources.push_back((dir / (std::string(name) + ".mp4")).string());
    {
      std::vector<std::thread> makers;
      std::vector<std::string> errors(kCameras);
      for (int c = 0; c < kCameras; ++c) {
        makers.emplace_back([&, c] {
          try {
            make_source(sources[static_cast<std::size_t>(c)], c, frames);
          } catch (const std::exception& e) {
            errors[static_cast<std::size_t>(c)] = e.what();
          }
        });
      }
      for (auto& t : makers) t.join();
      for (const auto& e : errors) {
        if (!e.empty()) throw std::runtime_error(e);
      }
    }
    uint64_t source_bytes = 0;
    for (const auto& s : sources) source_bytes += fs::file_size(s);

    const auto ident = identity(frames);
    const auto map = resampled(frames);
    lv::VideoOutputOptions h264;
    h264.codec = lv::VideoCodec::kH264;
    h264.allow_remux = false;
    lv::VideoOutputOptions av1;
    av1.codec = lv::VideoCodec::kAv1;
    av1.allow_remux = false;

    Timed remux, copy, h264_pipe, h264_bare, av1_pipe, av1_bare;
    for (int c = 0; c < kCameras; ++c) {
      const std::string& src = sources[static_cast<std::size_t>(c)];
      const std::string base = (dir / kNames[c]).string();
      remux.add(
          run_pipeline(src, ident, base + "_remux.mp4", lv::VideoOutputOptions{}, true, "h264"));
      copy.add(run_copy(src, base + "_copy.mp4"));
      {
        const auto decoded = decode_all(src);
        if (static_cast<int>(decoded.size()) != frames) {
          throw std::runtime_error("decoded " + std::to_string(decoded.size()) + " frames of " +
                                   src);
        }
        // The machine is shared: alternate which of the pair runs first (bare, pipeline /
        // pipeline, bare) so that a load change between the two cancels over the cameras.
        const bool bare_first = c % 2 == 0;
        for (int pass = 0; pass < 2; ++pass) {
          if ((pass == 0) == bare_first) {
            h264_bare.add(run_bare(decoded, map, base + "_h264_bare.mp4", h264));
            av1_bare.add(run_bare(decoded, map, base + "_av1_bare.mp4", av1));
          } else {
            h264_pipe.add(run_pipeline(src, map, base + "_h264.mp4", h264, false, "h264"));
            av1_pipe.add(run_pipeline(src, map, base + "_av1.mp4", av1, false, "av1"));
          }
        }
      }
      for (const char* suffix : {"_remux.mp4", "_copy.mp4", "_h264.mp4", "_av1.mp4",
                                 "_h264_bare.mp4", "_av1_bare.mp4"}) {
        fs::remove(base + suffix);
      }
    }

    using egomi::bench::BenchRow;
    const double episode_s = static_cast<double>(frames) / kFps;
    const std::string len = std::to_string(static_cast<int>(episode_s + 0.5)) + " s";
    const auto fps_of = [](const Timed& t) { return static_cast<double>(t.frames) / t.wall_s; };
    // Real time: three cameras' episode seconds per wall second of converting all three.
    const auto xrt_of = [&](const Timed& t) { return episode_s / t.wall_s; };
    const auto cores_of = [](const Timed& t) { return t.cpu_s / t.wall_s; };

    const std::string remux_case = "remux, 3x640x480@30, " + len;
    const std::string copy_case = "file copy of the same mp4s";
    report.add(BenchRow::measured(remux_case, "throughput", fps_of(remux), "frames/s"));
    report.add(BenchRow::measured(remux_case, "speed", xrt_of(remux), "x real time")
                   .against(copy_case, xrt_of(copy))
                   .with_target(">= 20x real time", xrt_of(remux) >= 20.0));
    report.add(BenchRow::measured(remux_case, "source size",
                                  static_cast<double>(source_bytes) / 1e6, "MB"));

    struct PathRows {
      std::string name;
      const Timed& pipe;
      const Timed& bare;
    };
    for (const PathRows& p : {PathRows{"h264 veryfast crf23 g2", h264_pipe, h264_bare},
                              PathRows{"svtav1 preset12 crf30 g2", av1_pipe, av1_bare}}) {
      const std::string pipe_case = p.name + ", 3x640x480@30, " + len + ", pipeline";
      const std::string bare_case = p.name + ", bare encoder (frames in memory)";
      report.add(BenchRow::measured(pipe_case, "throughput", fps_of(p.pipe), "frames/s")
                     .against(bare_case, fps_of(p.bare)));
      report.add(BenchRow::measured(pipe_case, "speed", xrt_of(p.pipe), "x real time")
                     .against(bare_case, xrt_of(p.bare)));
      BenchRow overhead = BenchRow::measured(pipe_case, "wall time", p.pipe.wall_s, "s")
                              .against(bare_case, p.bare.wall_s);
      overhead.ratio = p.pipe.wall_s / p.bare.wall_s;
      report.add(overhead.with_target("pipeline <= 1.15x bare encoder (ratio = pipeline / bare)",
                                      *overhead.ratio <= 1.15));
      report.add(
          BenchRow::measured(pipe_case, "CPU (process CPU / wall)", cores_of(p.pipe), "cores")
              .against(bare_case, cores_of(p.bare)));
      report.add(BenchRow::measured(pipe_case, "decoder thread busy / wall",
                                    p.pipe.decode_s / p.pipe.wall_s, "fraction"));
      report.add(
          BenchRow::measured(pipe_case, "output bitrate",
                             static_cast<double>(p.pipe.bytes) * 8.0 / 1e6 / (episode_s * kCameras),
                             "Mbit/s per camera"));
    }
    report.print_table();
    if (!options.json_path.empty()) report.write_json(options.json_path);
  } catch (const std::exception& e) {
    std::cerr << "convert: " << e.what() << "\n";
    status = 1;
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
  return status;
}
