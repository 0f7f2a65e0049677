// The 2F-85 RTU slave on a pty (see gripper_simulator.hpp).
#include "gripper_driver/gripper_simulator.hpp"

#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>

#include "services/core/clock.hpp"

namespace egomi::gripper {
namespace {

constexpr int64_t kGapNs = 20'000'000;  // a partial frame older than this is dropped

bool take_one(std::atomic<int>& n) {
  int v = n.load();
  while (v > 0) {
    if (n.compare_exchange_weak(v, v - 1)) return true;
  }
  return false;
}

}  // namespace

GripperSimulator::GripperSimulator(SimulatorOptions options)
    : options_(std::move(options)),
      model_(options_.model),
      pty_(PtyPair::open(options_.link_path)),
      rng_(options_.seed) {
  thread_ = std::thread([this] { serve(); });
}

GripperSimulator::~GripperSimulator() {
  stop_ = true;
  thread_.join();
}

double GripperSimulator::now_s() const { return ns_to_s(monotonic_ns()); }

std::string GripperSimulator::device_path() const {
  const std::lock_guard lock(mutex_);
  return pty_.device_path();
}

std::vector<ReceivedFrame> GripperSimulator::frames() const {
  const std::lock_guard lock(mutex_);
  return frames_;
}

void GripperSimulator::clear_frames() {
  const std::lock_guard lock(mutex_);
  frames_.clear();
}

SimulatorCounters GripperSimulator::counters() const {
  const std::lock_guard lock(mutex_);
  return counters_;
}

StatusRegisters GripperSimulator::status() {
  const std::lock_guard lock(mutex_);
  return model_.status(now_s());
}

CommandRegisters GripperSimulator::command() const {
  const std::lock_guard lock(mutex_);
  return model_.command();
}

void GripperSimulator::inject_fault(uint8_t gflt) {
  const std::lock_guard lock(mutex_);
  model_.inject_fault(gflt, now_s());
}

void GripperSimulator::clear_fault() {
  const std::lock_guard lock(mutex_);
  model_.clear_fault();
}

void GripperSimulator::set_object_raw(std::optional<uint8_t> object_raw) {
  const std::lock_guard lock(mutex_);
  model_.set_object_raw(object_raw);
}

void GripperSimulator::unplug() {
  const std::lock_guard lock(mutex_);
  pty_.close();
}

void GripperSimulator::replug() {
  const std::lock_guard lock(mutex_);
  pty_ = PtyPair::open(options_.link_path);
}

void GripperSimulator::power_cycle() {
  const std::lock_guard lock(mutex_);
  GripperModelOptions o = options_.model;
  model_ = GripperModel(o);
}

void GripperSimulator::serve() {
  Bytes rx;
  int64_t last_rx_ns = 0;
  while (!stop_) {
    int fd = -1;
    {
      const std::lock_guard lock(mutex_);
      fd = pty_.master_fd();
    }
    if (fd < 0) {
      rx.clear();
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      continue;
    }
    pollfd p{fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, 5);
    if (ready > 0 && (p.revents & POLLIN) != 0) {
      const std::lock_guard lock(mutex_);
      if (pty_.master_fd() != fd) continue;
      uint8_t buf[512];
      const ssize_t n = ::read(fd, buf, sizeof(buf));
      if (n > 0) {
        rx.insert(rx.end(), buf, buf + n);
        last_rx_ns = monotonic_ns();
      }
    } else if (ready > 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    while (!rx.empty()) {
      const ParseResult r = parse_request(rx);
      if (r.status == ParseStatus::kIncomplete) {
        if (monotonic_ns() - last_rx_ns > kGapNs) rx.clear();
        break;
      }
      if (r.status == ParseStatus::kUnsupported) {
        rx.clear();
        break;
      }
      ReceivedFrame frame;
      frame.mono_ns = monotonic_ns();
      frame.real_ns = realtime_ns();
      frame.bytes.assign(rx.begin(), rx.begin() + static_cast<std::ptrdiff_t>(r.length));
      frame.crc_ok = r.status == ParseStatus::kOk;
      rx.erase(rx.begin(), rx.begin() + static_cast<std::ptrdiff_t>(r.length));
      const std::size_t index = [&] {
        const std::lock_guard lock(mutex_);
        frames_.push_back(frame);
        if (!frame.crc_ok) ++counters_.bad_crc_requests;
        return frames_.size() - 1;
      }();
      if (!frame.crc_ok) continue;
      if (r.request.slave != options_.slave) {
        const std::lock_guard lock(mutex_);
        ++counters_.other_slave_requests;
        continue;
      }
      handle(r.request, r.length, frame.mono_ns);
      const std::lock_guard lock(mutex_);
      if (index < frames_.size()) frames_[index].reply_mono_ns = reply_mono_ns_;
      reply_mono_ns_ = 0;
      if (index < frames_.size() && r.request.write_address == kCommandAddress &&
          r.request.write_values.size() == kRegisterCount) {
        frames_[index].command = model_.command();
      }
    }
  }
}

void GripperSimulator::handle(const RtuRequest& req, std::size_t request_length, int64_t arrived_ns) {
  Bytes reply;
  {
    const std::lock_guard lock(mutex_);
    ++counters_.requests;
    const double t = now_s();
    model_.on_request(t);
    const bool reads = req.function == kFcReadInput || req.function == kFcReadHolding ||
                       req.function == kFcReadWrite;
    const bool writes = req.function == kFcWriteMultiple || req.function == kFcReadWrite;
    if (writes && (req.write_address != kCommandAddress || req.write_values.empty() ||
                   req.write_values.size() > kRegisterCount)) {
      reply = exception_reply(options_.slave, req.function, 0x02);
    } else if (reads && (req.read_address != kStatusAddress || req.read_count == 0 ||
                         req.read_count > kRegisterCount)) {
      reply = exception_reply(options_.slave, req.function, 0x02);
    } else {
      if (writes) {
        Registers regs = model_.command().to_registers();
        for (std::size_t i = 0; i < req.write_values.size(); ++i) regs[i] = req.write_values[i];
        model_.write_command(CommandRegisters::from_registers(regs), t);
      }
      if (reads) {
        const Registers s = model_.status(t).to_registers();
        reply = read_registers_reply(options_.slave, req.function,
                                     std::span<const uint16_t>(s.data(), req.read_count));
      } else {
        reply = write_registers_reply(options_.slave, req.write_address,
                                      static_cast<uint16_t>(req.write_values.size()));
      }
    }
    std::uniform_real_distribution<double> u(0.0, 1.0);
    if (take_one(silent_next_) || (options_.silent_rate > 0 && u(rng_) < options_.silent_rate)) {
      ++counters_.silent_requests;
      return;
    }
    if (take_one(wrong_slave_next_)) {
      reply[0] = static_cast<uint8_t>(options_.slave + 1);
      reply.resize(reply.size() - 2);
      append_crc(reply);
      ++counters_.wrong_slave_replies;
    } else if (take_one(corrupt_next_) || (options_.crc_error_rate > 0 && u(rng_) < options_.crc_error_rate)) {
      reply.back() ^= 0x5A;
      ++counters_.corrupted_replies;
    }
  }
  write_reply(std::move(reply), request_length, arrived_ns);
}

void GripperSimulator::write_reply(Bytes reply, std::size_t request_length, int64_t arrived_ns) {
  const double wire_s = static_cast<double>((request_length + reply.size()) * 10) / options_.baud;
  const int64_t due_ns = arrived_ns + s_to_ns(wire_s + options_.turnaround_s);
  const int64_t wait_ns = due_ns - monotonic_ns();
  if (wait_ns > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(wait_ns));
  const std::lock_guard lock(mutex_);
  const int fd = pty_.master_fd();
  if (fd < 0) return;
  reply_mono_ns_ = monotonic_ns();  // before the write: the driver cannot have the reply earlier
  std::size_t off = 0;
  while (off < reply.size()) {
    const ssize_t n = ::write(fd, reply.data() + off, reply.size() - off);
    if (n <= 0) {
      if (n < 0 && errno == EAGAIN) continue;
      return;
    }
    off += static_cast<std::size_t>(n);
  }
}

}  // namespace egomi::gripper
