// Benchmark dds-image: camera frames (640x480x3 and 1280x720x3) at 30 Hz between two
// processes. Three paths in the same run:
//   default      what a service gets without the zero-copy set-up: Fast DDS's default QoS
//                (reliable, keep last 1) and stock SHM transport (512 KiB segment), with
//                data-sharing off, write() of a caller-owned sample (localhost-only UDP)
//   shm-copy     our tuned copy path: best effort, 32 MiB SHM segment, write()
//   zero-copy    data-sharing on, the writer's loan filled in place, the reader's loan read
// Per path: median and p99 one-way latency (publish call to reader callback, CLOCK_REALTIME
// on one host), CPU per frame (publisher CPU per frame sent + subscriber CPU per frame
// received) and frames lost; and the OS floor, a pipe wake-up between two processes. The
// publisher is a child process of this one (--role pub). Targets (issue 2): zero-copy median >= 10x lower than default; 720p
// zero-copy median < 0.3 ms on this machine.

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <memory>
#include <mutex>
#include <sys/wait.h>
#include <unistd.h>
#include <sstream>
#include <string>
#include <vector>

#include "services/core/clock.hpp"
#include "services/core/shutdown_signal.hpp"
#include "services/dds/reader.hpp"
#include "services/dds/writer.hpp"
#include "tests/bench/bench_report.hpp"
#include "tests/bench/bench_options.hpp"
#include "tests/support/dds_harness.hpp"
#include "tests/support/process.hpp"

namespace {

namespace msg = egomi::msg;
using egomi::dds::QosProfile;

struct PathSpec {
  std::string name;
  std::string participant_profile;
  QosProfile qos;
  bool loan;
};

const std::vector<PathSpec>& paths() {
  static const std::vector<PathSpec> kPaths = {
      {"default", "egomi.localhost.stock_shm", QosProfile::kStock, false},
      {"shm-copy", "egomi.localhost", QosProfile::kImageCopy, false},
      {"zero-copy", "egomi.localhost", QosProfile::kImage, true}};
  return kPaths;
}

const PathSpec& path_named(const std::string& name) {
  for (const auto& p : paths()) {
    if (p.name == name) return p;
  }
  throw std::invalid_argument("unknown path " + name);
}

double process_cpu_s() { return egomi::ns_to_s(egomi::clock_ns(CLOCK_PROCESS_CPUTIME_ID)); }

// The first and last 4 valid bytes carry the frame number, so the reader checks that the
// frame's content (not only its header) crossed.
template <class Img>
void stamp_content(Img& img, uint32_t frame, std::size_t valid_bytes) {
  std::memcpy(img.data().data(), &frame, 4);
  std::memcpy(img.data().data() + valid_bytes - 4, &frame, 4);
}

// Publishes at rate_hz until SIGTERM, then prints its CPU time and frame count.
template <class Img>
int run_publisher(uint32_t domain, const PathSpec& path, int width, int height, double rate_hz) {
  egomi::ShutdownSignal shutdown;
  auto opts = egomi::testing::localhost_options(domain, "bench_pub");
  opts.participant_profile = path.participant_profile;
  const std::size_t valid = static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3;
  std::vector<uint8_t> camera(valid);
  for (std::size_t i = 0; i < valid; ++i) camera[i] = static_cast<uint8_t>(i * 31);
  uint32_t sent = 0;
  double cpu_s = 0.0;
  {
    auto participant = egomi::dds::Participant::create(opts);
    egomi::dds::Writer<Img> writer(participant, "bench/image", path.qos);
    auto heap = std::make_unique<Img>();
    if (!writer.wait_for_readers(1, 20.0)) return 3;
    const double cpu0 = process_cpu_s();
    const int64_t period_ns = egomi::s_to_ns(1.0 / rate_hz);
    int64_t next = egomi::monotonic_ns();
    auto fill = [&](Img& img) {
      img.width_px(static_cast<uint16_t>(width));
      img.height_px(static_cast<uint16_t>(height));
      img.step_bytes(static_cast<uint32_t>(width * 3));
      img.encoding(msg::kPixelBgr8);
      img.seq(sent);
      std::memcpy(img.data().data(), camera.data(), valid);  // the camera driver's copy
      stamp_content(img, sent, valid);
    };
    while (!shutdown.requested()) {
      if (path.loan) {
        auto loan = writer.loan();
        fill(*loan);
        loan->stamp_ns(egomi::realtime_ns());
        writer.publish(std::move(loan));
      } else {
        fill(*heap);
        heap->stamp_ns(egomi::realtime_ns());
        writer.write(*heap);
      }
      ++sent;
      next += period_ns;
      shutdown.wait_for(egomi::ns_to_s(next - egomi::monotonic_ns()));
    }
    cpu_s = process_cpu_s() - cpu0;
  }
  std::printf("cpu_s %.9f frames %u\n", cpu_s, sent);
  return 0;
}

struct CaseResult {
  std::vector<double> latency_ms;
  double cpu_per_frame_ms = std::nan("");
  uint64_t corrupt = 0;
  uint64_t lost = 0;  // frames the publisher sent that never arrived (seq gaps)
};

template <class Img>
CaseResult run_case(const std::string& self, const PathSpec& path, int width, int height,
                    int frames, int warmup) {
  const egomi::testing::DomainLease domain;
  auto opts = egomi::testing::localhost_options(domain.id(), "bench_sub");
  opts.participant_profile = path.participant_profile;
  CaseResult result;
  std::mutex mutex;
  std::atomic<int> received{0};
  result.latency_ms.reserve(static_cast<std::size_t>(frames));
  const std::size_t valid = static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3;
  double sub_cpu_s = 0.0;
  egomi::testing::Process pub(
      self, {"--role", "pub", "--domain", domain.str(), "--path", path.name, "--size",
             std::to_string(width) + "x" + std::to_string(height)});
  int64_t last_seq = -1;
  {
    auto participant = egomi::dds::Participant::create(opts);
    double cpu0 = 0.0;
    egomi::dds::Reader<Img> reader(participant, "bench/image", path.qos,
                                   [&](const Img& img, const egomi::dds::SampleMeta&) {
      const double latency_ms = static_cast<double>(egomi::realtime_ns() - img.stamp_ns()) * 1e-6;
      uint32_t first = 0;
      uint32_t last = 0;
      std::memcpy(&first, img.data().data(), 4);
      std::memcpy(&last, img.data().data() + valid - 4, 4);
      std::lock_guard lock(mutex);
      const int n = ++received;
      if (n > warmup + frames) return;
      if (first != img.seq() || last != img.seq()) ++result.corrupt;
      if (n == warmup) cpu0 = process_cpu_s();
      if (n > warmup) {
        result.latency_ms.push_back(latency_ms);
        if (last_seq >= 0 && img.seq() > last_seq + 1) result.lost += img.seq() - last_seq - 1;
        if (n == warmup + frames) sub_cpu_s = process_cpu_s() - cpu0;
      }
      last_seq = img.seq();
    });
    // A lossy path (the reliable default drops most large frames) delivers fewer frames in
    // the time; the case then reports what arrived, with the losses.
    const double timeout_s = (frames + warmup) / 30.0 * 1.5 + 10.0;
    egomi::testing::wait_until([&] { return received >= warmup + frames || !pub.running(); },
                               timeout_s, 0.01);
  }
  pub.terminate(10.0);
  double pub_cpu_s = std::nan("");
  unsigned pub_frames = 0;
  std::istringstream out(pub.stdout_text());
  std::string word;
  while (out >> word) {
    if (word == "cpu_s") out >> pub_cpu_s;
    if (word == "frames") out >> pub_frames;
  }
  if (pub_frames > 0 && !result.latency_ms.empty()) {
    // The publisher's CPU covers all its frames, the subscriber's the measured ones.
    result.cpu_per_frame_ms = (pub_cpu_s / pub_frames +
                               sub_cpu_s / static_cast<double>(result.latency_ms.size())) * 1e3;
  }
  return result;
}

// The operating system's floor for waking another process: a child writes CLOCK_REALTIME
// stamps into a pipe at 30 Hz, this process blocks in read(). Zero-copy DDS cannot beat it.
std::vector<double> pipe_wakeup_latency_ms(int frames) {
  int fds[2];
  if (pipe(fds) != 0) return {};
  const pid_t child = fork();
  if (child == 0) {
    close(fds[0]);
    for (int i = 0; i < frames; ++i) {
      const int64_t t = egomi::realtime_ns();
      if (write(fds[1], &t, sizeof(t)) != sizeof(t)) break;
      usleep(33'333);
    }
    _exit(0);
  }
  close(fds[1]);
  std::vector<double> out;
  int64_t t = 0;
  while (static_cast<int>(out.size()) < frames && read(fds[0], &t, sizeof(t)) == sizeof(t)) {
    out.push_back(static_cast<double>(egomi::realtime_ns() - t) * 1e-6);
  }
  close(fds[0]);
  waitpid(child, nullptr, 0);
  return out;
}

int run_all(const std::string& self, const std::string& json_path, bool quick) {
  // Other DDS tests on this host count /dev/shm files: do not run beside them.
  const egomi::testing::ShmLock shm_lock;
  const int frames = quick ? 40 : 300;
  const int warmup = 10;
  egomi::bench::BenchReport report("dds-image");
  bool all_ok = true;
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{640, 480}, {1280, 720}}) {
    const std::string size = std::to_string(w) + "x" + std::to_string(h);
    double default_median = std::nan("");
    for (const auto& path : paths()) {
      const CaseResult r = w == 640 ? run_case<msg::ImageVga>(self, path, w, h, frames, warmup)
                                    : run_case<msg::ImageHd>(self, path, w, h, frames, warmup);
      const std::string c = size + " " + path.name;
      const double median = egomi::bench::percentile(r.latency_ms, 0.5);
      const double p99 = egomi::bench::percentile(r.latency_ms, 0.99);
      std::fprintf(stderr, "%-22s %zu/%d frames, %llu lost, %llu corrupt\n", c.c_str(),
                   r.latency_ms.size(), frames, static_cast<unsigned long long>(r.lost),
                   static_cast<unsigned long long>(r.corrupt));
      // Corruption fails the run; so does our own paths delivering nothing. The default path
      // may deliver nothing at all under load (reliable keep-last-1 fragments never finish):
      // that is a measured property, reported in its rows, not a failure of the benchmark.
      all_ok = all_ok && r.corrupt == 0 && (path.name == "default" || !r.latency_ms.empty());
      if (path.name == "default") default_median = median;
      using egomi::bench::BenchRow;
      BenchRow row = BenchRow::measured(c, "median_latency_ms", median, "ms");
      if (path.name != "default") row = row.against(size + " default", default_median);
      if (path.name == "zero-copy") {
        row = row.with_target(">= 10x lower than default", *row.ratio >= 10.0);
      }
      report.add(row);
      report.add(BenchRow::measured(c, "p99_latency_ms", p99, "ms"));
      report.add(BenchRow::measured(c, "cpu_per_frame_ms", r.cpu_per_frame_ms, "ms"));
      report.add(BenchRow::measured(c, "delivered_frames", static_cast<double>(r.latency_ms.size()),
                                    "frames"));
      report.add(BenchRow::measured(c, "lost_frames", static_cast<double>(r.lost), "frames"));
      if (path.name == "zero-copy" && w == 1280) {
        report.add(BenchRow::measured(c, "median_latency_ms", median, "ms")
                       .against(size + " default", default_median)
                       .with_target("< 0.3 ms on this machine", median < 0.3));
      }
    }
  }
  const auto floor_ms = pipe_wakeup_latency_ms(frames);
  report.add(egomi::bench::BenchRow::measured("pipe wake-up (OS floor)", "median_latency_ms",
                                              egomi::bench::percentile(floor_ms, 0.5), "ms"));
  report.print_table();
  if (!json_path.empty()) report.write_json(json_path);
  if (!all_ok) std::fprintf(stderr, "dds-image: a corrupt frame, or shm-copy/zero-copy delivered none\n");
  return all_ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Benchmark dds-image: image latency and CPU, zero-copy vs default", "dds-image");
  std::string role = "main", path = "zero-copy", size = "640x480";
  uint32_t domain = 0;
  egomi::bench::BenchOptions options;
  egomi::bench::add_bench_options(app, options);
  app.add_option("--role", role, "main, or pub (internal: the publisher child)");
  app.add_option("--domain", domain, "internal: DDS domain of the pub role");
  app.add_option("--path", path, "internal: default, shm-copy, zero-copy");
  app.add_option("--size", size, "internal: WIDTHxHEIGHT");
  CLI11_PARSE(app, argc, argv);
  const std::string self = egomi::testing::project_binary("egomi_bench_dds_image");
  if (role == "pub") {
    const bool vga = size == "640x480";
    return vga ? run_publisher<msg::ImageVga>(domain, path_named(path), 640, 480, 30.0)
               : run_publisher<msg::ImageHd>(domain, path_named(path), 1280, 720, 30.0);
  }
  return run_all(self, options.json_path, options.quick);
}
