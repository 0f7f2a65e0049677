// Benchmark `gateway` (docs/benchmarks.md, issue 3 item 10). Each row has a baseline
// measured in the same run:
//  - ensemble + publish per tick, H = 40, D = 29, 40 overlapping chunks (ACT) vs latest-only;
//  - encoding an observation of three 224x224x3 images, two keyframes and the state vs a
//    memcpy of the same bytes;
//  - round trip of that observation against the replay server (zero artificial latency)
//    vs a 1-byte TCP ping-pong on loopback (the OS floor);
//  - 25 Hz tick lateness (the gateway's scheduling: ShutdownSignal::wait_for to the next
//    multiple of 40 ms of CLOCK_REALTIME) while inference runs vs with nothing else running.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <random>
#include <thread>

#include "egomi_msgs/EndEffector.h"
#include "policy_gateway/openpi_client.hpp"
#include "policy_gateway/openpi_protocol.hpp"
#include "policy_gateway/temporal_ensembler.hpp"
#include "services/core/clock.hpp"
#include "services/core/shutdown_signal.hpp"
#include "services/dds/writer.hpp"
#include "services/math/ee_vector.hpp"
#include "tests/bench/bench_report.hpp"
#include "tests/bench/bench_options.hpp"
#include "tests/support/dds_harness.hpp"
#include "tests/support/process.hpp"

namespace {

namespace msg = egomi::msg;
namespace testing = egomi::testing;
namespace bench = egomi::bench;
using egomi::monotonic_ns;
using egomi::realtime_ns;
using egomi::ns_to_s;
using egomi::ShutdownSignal;
namespace math = egomi::math;
using namespace egomi::gateway;
using bench::BenchRow;
using bench::percentile;
constexpr int64_t kDtNs = 40'000'000;

ClientOptions client_options(const std::string& url, double connect_timeout_s, double receive_timeout_s) {
  ClientOptions o;
  o.url = url;
  o.connect_timeout_s = connect_timeout_s;
  o.receive_timeout_s = receive_timeout_s;
  return o;
}

TemporalEnsembler make_ensembler(EnsembleMode mode, int64_t t0_ns) {
  EnsemblerOptions o;
  o.mode = mode;
  TemporalEnsembler ens(o);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int c = 0; c < 40; ++c) {
    ActionChunk chunk;
    chunk.t0_ns = t0_ns + (c - 39) * kDtNs;  // 40 chunks that all cover t0..t0+dt
    for (int k = 0; k < 80; ++k) {
      math::EeSample s;
      for (Eigen::Isometry3d* X : {&s.X_WL, &s.X_WR, &s.X_WH}) {
        X->linear() = Eigen::AngleAxisd(u(rng), Eigen::Vector3d(u(rng), u(rng), 1.0).normalized()).toRotationMatrix();
        X->translation() = Eigen::Vector3d(u(rng), u(rng), u(rng));
      }
      chunk.samples_W.push_back(s);
    }
    ens.add(chunk);
  }
  return ens;
}

// Median microseconds of tick + pack + write, ticking the same time (40 contributing chunks).
double tick_publish_us(EnsembleMode mode, egomi::dds::Writer<msg::EeTarget>& writer, int n) {
  const int64_t t0 = 1'000'000 * kDtNs;
  TemporalEnsembler ens = make_ensembler(mode, t0);
  std::vector<double> us;
  msg::EeTarget m;
  for (int i = 0; i < n; ++i) {
    const int64_t a = monotonic_ns();
    const TickResult r = ens.tick(t0, std::nullopt);
    const math::EeVector v = math::pack_ee(r.target_W);
    std::memcpy(m.ee().data(), v.data(), sizeof(double) * 29);
    m.contributing_chunks(static_cast<uint16_t>(r.contributing_chunks));
    m.stamp_ns(t0);
    writer.write(m);
    us.push_back(static_cast<double>(monotonic_ns() - a) * 1e-3);
    if (r.contributing_chunks != (mode == EnsembleMode::kLatest ? 40 : 40)) std::abort();
  }
  return percentile(us, 0.5);
}

struct Observation {
  std::vector<std::vector<uint8_t>> images;
  std::vector<float> state = std::vector<float>(29, 0.0F);
  ObservationView view;
};

Observation make_observation() {
  Observation o;
  o.images.assign(5, std::vector<uint8_t>(3 * 224 * 224));
  for (auto& im : o.images) for (std::size_t i = 0; i < im.size(); ++i) im[i] = static_cast<uint8_t>(i);
  for (int i : {0, 3, 10, 13, 20, 23}) o.state[static_cast<std::size_t>(i)] = 1.0F;
  o.view.state = {DType::kFloat32, {29}, reinterpret_cast<const uint8_t*>(o.state.data()), 4 * 29};
  const char* names[] = {"cam_high", "cam_left_wrist", "cam_right_wrist", "keyframe_0", "keyframe_1"};
  for (std::size_t i = 0; i < 5; ++i) o.view.images.push_back({names[i], {DType::kUint8, {3, 224, 224}, o.images[i].data(), o.images[i].size()}});
  o.view.prompt = "pick up the cup";
  return o;
}

// 1-byte ping-pong over loopback TCP, median ms.
double tcp_floor_ms(int n) {
  const int lfd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  inet_pton(AF_INET, "127.0.0.1", &addr.sin_addr);
  bind(lfd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr));
  listen(lfd, 1);
  socklen_t len = sizeof(addr);
  getsockname(lfd, reinterpret_cast<sockaddr*>(&addr), &len);
  std::thread echo([lfd, n] {
    const int fd = accept(lfd, nullptr, nullptr);
    char c;
    for (int i = 0; i < n && read(fd, &c, 1) == 1; ++i) {
      if (write(fd, &c, 1) != 1) break;
    }
    close(fd);
  });
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  const int one = 1;
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
  std::vector<double> ms;
  if (connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0) {
    char c = 'x';
    for (int i = 0; i < n; ++i) {
      const int64_t a = monotonic_ns();
      if (write(fd, &c, 1) != 1 || read(fd, &c, 1) != 1) break;
      ms.push_back(static_cast<double>(monotonic_ns() - a) * 1e-6);
    }
  }
  close(fd);
  echo.join();
  close(lfd);
  return percentile(ms, 0.5);
}

// Lateness of 25 Hz ticks scheduled like the gateway's control loop, p99 ms.
double tick_lateness_p99_ms(ShutdownSignal& signal, int ticks) {
  std::vector<double> late_ms;
  int64_t tick = (realtime_ns() / kDtNs + 1) * kDtNs;
  for (int i = 0; i < ticks; ++i) {
    const int64_t wait = tick - realtime_ns();
    if (wait > 0) signal.wait_for(ns_to_s(wait));
    late_ms.push_back(static_cast<double>(realtime_ns() - tick) * 1e-6);
    tick += kDtNs;
  }
  return percentile(late_ms, 0.99);
}

}  // namespace

int main(int argc, char** argv) {
  ShutdownSignal signal;
  CLI::App app("Benchmark gateway: ensembling, encoding, round trip, tick jitter", "gateway");
  egomi::bench::BenchOptions options;
  egomi::bench::add_bench_options(app, options);
  CLI11_PARSE(app, argc, argv);
  const int n = options.quick ? 200 : 5000;
  bench::BenchReport report("gateway");

  const testing::DomainLease domain;
  auto participant = egomi::dds::Participant::create(testing::localhost_options(domain.id(), "bench"));
  egomi::dds::Writer<msg::EeTarget> writer(participant, "bench/target_ee", egomi::dds::QosProfile::kCommand);
  const double latest_us = tick_publish_us(EnsembleMode::kLatest, writer, n);
  const double act_us = tick_publish_us(EnsembleMode::kAct, writer, n);
  report.add(BenchRow::measured("ensemble ACT 40 chunks + publish", "median", act_us, "us")
                 .against("latest-only + publish", latest_us)
                 .with_target("<= 20 us median", act_us <= 20.0));

  Observation obs = make_observation();
  msgpack::sbuffer buf(1 << 20);
  std::vector<uint8_t> copy(5 * 3 * 224 * 224 + 29 * 4);
  std::vector<double> enc_ms;
  std::vector<double> cpy_ms;
  for (int i = 0; i < (options.quick ? 50 : 1000); ++i) {
    int64_t a = monotonic_ns();
    encode_observation(ObservationKeys{}, obs.view, buf);
    enc_ms.push_back(static_cast<double>(monotonic_ns() - a) * 1e-6);
    a = monotonic_ns();
    std::size_t at = 0;
    for (const auto& im : obs.images) {
      std::memcpy(copy.data() + at, im.data(), im.size());
      at += im.size();
    }
    std::memcpy(copy.data() + at, obs.state.data(), 29 * 4);
    cpy_ms.push_back(static_cast<double>(monotonic_ns() - a) * 1e-6);
  }
  const double enc = percentile(enc_ms, 0.5);
  report.add(BenchRow::measured("encode observation (3 images, 2 keyframes, state)", "median", enc, "ms")
                 .against("memcpy of the same bytes", percentile(cpy_ms, 0.5))
                 .with_target("<= 0.2 ms median", enc <= 0.2));

  testing::Process server(testing::project_binary("egomi_replay_server"),
                          {"--port", "0", "--latency-ms", "0", "--jitter-ms", "0", "--log-level", "warn"});
  if (!server.wait_for_output("listening on ws://127.0.0.1:", 10.0)) {
    std::fprintf(stderr, "replay server did not start: %s\n", server.stderr_text().c_str());
    return 1;
  }
  const std::string out = server.stdout_text();
  const std::string url = "ws://127.0.0.1:" + out.substr(out.rfind(':') + 1, out.find('\n', out.rfind(':')) - out.rfind(':') - 1);
  OpenpiClient client(client_options(url, 2.0, 2.0));
  client.connect();
  std::vector<double> rtt_ms;
  for (int i = 0; i < (options.quick ? 20 : 500); ++i) {
    const int64_t a = monotonic_ns();
    const auto reply = client.infer(buf.data(), buf.size());
    rtt_ms.push_back(static_cast<double>(monotonic_ns() - a) * 1e-6);
    if (decode_response(reply.data(), reply.size(), 40, 29).error != ResponseError::kNone) {
      std::fprintf(stderr, "bad reply from the replay server\n");
      return 1;
    }
  }
  const double rtt = percentile(rtt_ms, 0.5);
  report.add(BenchRow::measured("round trip vs replay server (0 ms latency)", "median", rtt, "ms")
                 .against("1-byte TCP ping-pong on loopback", tcp_floor_ms(options.quick ? 100 : 2000))
                 .with_target("<= 0.4 ms median", rtt <= 0.4));

  client.disconnect();
  server.terminate(5.0);
  // Tick jitter against a server with the default stand-in latency (40 +- 5 ms), as the
  // gateway runs in operation.
  testing::Process gpu_like(testing::project_binary("egomi_replay_server"),
                            {"--port", "0", "--log-level", "warn"});
  if (!gpu_like.wait_for_output("listening on ws://127.0.0.1:", 10.0)) return 1;
  const std::string out2 = gpu_like.stdout_text();
  OpenpiClient slow_client(client_options("ws://127.0.0.1:" + out2.substr(out2.rfind(':') + 1, out2.find('\n', out2.rfind(':')) - out2.rfind(':') - 1), 2.0, 2.0));
  slow_client.connect();
  const int ticks = options.quick ? 25 : 250;
  const double idle_p99 = tick_lateness_p99_ms(signal, ticks);
  std::atomic<bool> stop{false};
  std::atomic<int> inferences{0};
  std::thread inference([&] {
    while (!stop) {
      const auto reply = slow_client.infer(buf.data(), buf.size());
      const DecodedResponse r = decode_response(reply.data(), reply.size(), 40, 29);
      if (r.error == ResponseError::kNone) ++inferences;
    }
  });
  const double busy_p99 = tick_lateness_p99_ms(signal, ticks);
  stop = true;
  inference.join();
  report.add(BenchRow::measured("25 Hz tick lateness, inference at 40+-5 ms (" + std::to_string(inferences.load()) + " replies)",
                                "p99", busy_p99, "ms")
                 .against("the same loop, nothing else running", idle_p99)
                 .with_target("p99 <= 1 ms", busy_p99 <= 1.0));
  slow_client.disconnect();
  gpu_like.terminate(5.0);
  report.print_table();
  if (!options.json_path.empty()) report.write_json(options.json_path);
  return 0;
}
