// egomi_can_dump: prints the frames on a CAN bus URL (socketcan:..., udp:...), optionally
// sending frames first (cansend's syntax), then the bus counters. For checking a bus by hand:
//   egomi_can_dump udp:                       every frame on the default userspace bus
//   egomi_can_dump 'udp:?fd=true' --send 123#0102 --send 12345678##1aabb --count 5
#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>
#include <vector>

#include "services/can/bus_url.hpp"
#include "services/can/can_error.hpp"
#include "services/core/clock.hpp"
#include "services/core/shutdown_signal.hpp"

namespace {

using egomi::can::CanFrame;

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// cansend syntax: ID#DATA (classic), ID#R[len] (remote), ID##F DATA (FD; F is the flags nibble,
// 1 = BRS, 2 = ESI). An id of 8 hex digits is extended. Returns false on a malformed spec.
bool parse_frame_spec(const std::string& spec, CanFrame* frame) {
  const std::size_t hash = spec.find('#');
  if (hash == std::string::npos || hash == 0 || (hash != 3 && hash != 8)) return false;
  CanFrame f;
  for (std::size_t i = 0; i < hash; ++i) {
    const int v = hex_value(spec[i]);
    if (v < 0) return false;
    f.id = (f.id << 4) | static_cast<uint32_t>(v);
  }
  f.extended = hash == 8;
  if (f.id > (f.extended ? egomi::can::kExtendedIdMask : egomi::can::kStandardIdMask)) return false;
  std::size_t pos = hash + 1;
  if (pos < spec.size() && spec[pos] == 'R') {
    f.remote = true;
    f.len = pos + 1 < spec.size() ? static_cast<uint8_t>(hex_value(spec[pos + 1])) : 0;
    *frame = f;
    return f.len <= 8;
  }
  if (pos < spec.size() && spec[pos] == '#') {
    f.fd = true;
    if (pos + 1 >= spec.size()) return false;
    const int flags = hex_value(spec[pos + 1]);
    if (flags < 0) return false;
    f.brs = (flags & 1) != 0;
    f.esi = (flags & 2) != 0;
    pos += 2;
  }
  std::size_t len = 0;
  for (; pos < spec.size(); pos += 2) {
    if (spec[pos] == '.') {
      --pos;
      continue;
    }
    if (pos + 1 >= spec.size() || len >= egomi::can::kFdMaxLen) return false;
    const int hi = hex_value(spec[pos]);
    const int lo = hex_value(spec[pos + 1]);
    if (hi < 0 || lo < 0) return false;
    f.data[len++] = static_cast<uint8_t>(hi << 4 | lo);
  }
  f.len = static_cast<uint8_t>(len);
  *frame = f;
  return egomi::can::valid_length(f.fd, len);
}

}  // namespace

int main(int argc, char** argv) {
  egomi::ShutdownSignal shutdown;
  CLI::App app{
      "Print the frames on a CAN bus (socketcan:IFACE[?fd=true] or "
      "udp:[GROUP[:PORT]][?iface=A&ttl=N&fd=true])"};
  std::string url;
  std::vector<std::string> sends;
  uint64_t count = 0;
  double timeout_s = 0.0;
  app.add_option("url", url, "bus URL, e.g. udp: or socketcan:vcan0")->required();
  app.add_option("--send", sends, "frame to send first, cansend syntax (123#0102, 123##1aabb)");
  app.add_option("--count", count, "stop after this many frames (0: no limit)");
  app.add_option("--timeout-s", timeout_s, "stop after this many seconds (0: no limit)");
  CLI11_PARSE(app, argc, argv);

  std::unique_ptr<egomi::can::CanBus> bus;
  try {
    bus = egomi::can::open_bus(url);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "egomi_can_dump: %s\n", e.what());
    return 1;
  }
  for (const std::string& spec : sends) {
    CanFrame frame;
    if (!parse_frame_spec(spec, &frame)) {
      std::fprintf(stderr, "egomi_can_dump: bad frame \"%s\": expected ID#HEX, ID#R or ID##FHEX\n",
                   spec.c_str());
      return 2;
    }
    if (!bus->send(frame)) {
      std::fprintf(stderr, "egomi_can_dump: %s\n", bus->last_error().c_str());
      return 1;
    }
  }
  const int64_t end_ns =
      timeout_s > 0.0 ? egomi::monotonic_ns() + egomi::s_to_ns(timeout_s) : INT64_MAX;
  uint64_t received = 0;
  int status = 0;
  while (!shutdown.requested() && (count == 0 || received < count)) {
    const int64_t now_ns = egomi::monotonic_ns();
    if (now_ns >= end_ns) break;
    const int64_t deadline_ns = std::min(end_ns, now_ns + 200'000'000);
    CanFrame frame;
    const egomi::can::RecvStatus result = bus->receive(&frame, deadline_ns);
    if (result == egomi::can::RecvStatus::kError) {
      std::fprintf(stderr, "egomi_can_dump: %s\n", bus->last_error().c_str());
      status = 1;
      break;
    }
    if (result != egomi::can::RecvStatus::kFrame) continue;
    ++received;
    std::printf("%.6f %s", egomi::ns_to_s(frame.stamp_ns), to_string(frame).c_str());
    if (frame.error) {
      std::printf(" (%s)", to_string(egomi::can::decode_error_frame(frame)).c_str());
    }
    std::printf("\n");
    std::fflush(stdout);
  }
  const egomi::can::BusCounters& c = bus->counters();
  std::fprintf(
      stderr,
      "counters of %s: sent %llu, received %llu, malformed %llu, filtered %llu, own dropped %llu, "
      "send errors %llu, receive errors %llu\n",
      bus->name().c_str(), static_cast<unsigned long long>(c.frames_sent.load()),
      static_cast<unsigned long long>(c.frames_received.load()),
      static_cast<unsigned long long>(c.malformed.load()),
      static_cast<unsigned long long>(c.filtered.load()),
      static_cast<unsigned long long>(c.own_dropped.load()),
      static_cast<unsigned long long>(c.send_errors.load()),
      static_cast<unsigned long long>(c.receive_errors.load()));
  return status;
}
