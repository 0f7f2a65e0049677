// Implementation of the simulator's bus loop (sim_bus_runner.hpp).
#include "services/dm/sim_bus_runner.hpp"

#include <pthread.h>
#include <sys/prctl.h>

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstring>
#include <utility>

#include "services/can/bus_url.hpp"
#include "services/core/clock.hpp"

namespace egomi::can::dm {

namespace {

// Logs the 1st, 10th, 100th, ... occurrence of a problem.
bool should_log(uint64_t count) {
  while (count >= 10 && count % 10 == 0) count /= 10;
  return count == 1;
}

}  // namespace

SimBusRunner::SimBusRunner(const SimRunnerOptions& options) : SimBusRunner(open_bus(options.bus_url), options) {}

SimBusRunner::SimBusRunner(std::unique_ptr<CanBus> bus, const SimRunnerOptions& options)
    : options_(options),
      bus_(std::move(bus)),
      tick_ns_(std::max<int64_t>(10'000, static_cast<int64_t>(options.tick_s * 1e9))),
      bank_(options.bank, monotonic_ns()) {}

SimBusRunner::~SimBusRunner() { stop(); }

void SimBusRunner::start() {
  if (thread_.joinable()) return;
  stop_ = false;
  thread_ = std::thread([this] { loop(); });
}

void SimBusRunner::stop() {
  if (!thread_.joinable()) return;
  stop_ = true;
  thread_.join();
  std::lock_guard lock(mutex_);
  pending_.clear();
}

void SimBusRunner::loop() {
  // Replies are due at µs precision: ask the kernel not to coalesce this thread's wake-ups.
  ::prctl(PR_SET_TIMERSLACK, 1000UL, 0UL, 0UL, 0UL);
  if (options_.realtime_priority > 0) {
    const sched_param param{options_.realtime_priority};
    const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
    if (err != 0) {
      spdlog::warn("motor-sim: SCHED_FIFO {} refused: {}", options_.realtime_priority, std::strerror(err));
    }
  }
  while (!stop_) {
    try {
      iterate();
    } catch (const std::exception& e) {
      uint64_t n = 0;
      {
        std::lock_guard lock(mutex_);
        n = ++counters_.loop_errors;
      }
      if (should_log(n)) spdlog::error("motor-sim: loop error ({} so far): {}", n, e.what());
    }
  }
}

void SimBusRunner::iterate() {
  int64_t now = monotonic_ns();
  send_due(now);
  int64_t deadline = now + tick_ns_;
  {
    std::lock_guard lock(mutex_);
    if (!pending_.empty()) deadline = std::min(deadline, pending_.front().send_ns);
  }
  CanFrame frame;
  const RecvStatus status = bus_->receive(&frame, deadline);
  now = monotonic_ns();
  if (status == RecvStatus::kFrame) {
    std::vector<TimedFrame> out;
    {
      std::lock_guard lock(mutex_);
      ++counters_.frames_received;
      out = bank_.handle(frame, now);
    }
    enqueue(std::move(out));
  } else if (status == RecvStatus::kError) {
    uint64_t n = 0;
    {
      std::lock_guard lock(mutex_);
      n = ++counters_.receive_errors;
    }
    if (should_log(n)) spdlog::warn("motor-sim: receive on {} failed ({} so far): {}", bus_->name(), n, bus_->last_error());
    // A failing transport fails at once: do not spin on it.
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  std::lock_guard lock(mutex_);
  bank_.advance(now);
}

void SimBusRunner::enqueue(std::vector<TimedFrame> frames) {
  std::lock_guard lock(mutex_);
  for (auto& f : frames) pending_.push_back(std::move(f));
}

void SimBusRunner::send_due(int64_t now_ns) {
  std::vector<TimedFrame> due;
  {
    std::lock_guard lock(mutex_);
    while (!pending_.empty() && pending_.front().send_ns <= now_ns) {
      due.push_back(pending_.front());
      pending_.pop_front();
    }
  }
  for (const auto& f : due) {
    const bool ok = bus_->send(f.frame);
    const int64_t late = monotonic_ns() - f.send_ns;
    uint64_t errors = 0;
    {
      std::lock_guard lock(mutex_);
      if (ok) {
        ++counters_.frames_sent;
      } else {
        errors = ++counters_.send_errors;
      }
      counters_.max_send_late_ns = std::max(counters_.max_send_late_ns, late);
    }
    if (errors != 0 && should_log(errors)) {
      spdlog::warn("motor-sim: send on {} failed ({} so far): {}", bus_->name(), errors, bus_->last_error());
    }
  }
}

bool SimBusRunner::inject_fault(uint16_t id, MotorState state) {
  return inject_fault_code(id, static_cast<uint8_t>(state));
}

bool SimBusRunner::inject_fault_code(uint16_t id, uint8_t code) {
  std::lock_guard lock(mutex_);
  return bank_.inject_fault(id, code, monotonic_ns());
}

bool SimBusRunner::clear_error(uint16_t id) {
  std::lock_guard lock(mutex_);
  return bank_.clear_error(id, monotonic_ns());
}

bool SimBusRunner::drop_next_replies(uint16_t id, int n) {
  std::lock_guard lock(mutex_);
  return bank_.drop_next_replies(id, n);
}

bool SimBusRunner::set_drop_rate(uint16_t id, double fraction) {
  std::lock_guard lock(mutex_);
  return bank_.set_drop_rate(id, fraction);
}

void SimBusRunner::emit_garbage(int n) {
  std::lock_guard lock(mutex_);
  for (auto& f : bank_.garbage(n, monotonic_ns())) pending_.push_back(std::move(f));
}

void SimBusRunner::clear_injections() {
  std::lock_guard lock(mutex_);
  bank_.clear_injections(monotonic_ns());
}

std::vector<MotorStatus> SimBusRunner::status() const {
  std::lock_guard lock(mutex_);
  return bank_.status();
}

std::optional<MotorStatus> SimBusRunner::status(uint16_t id) const {
  std::lock_guard lock(mutex_);
  return bank_.status(id);
}

BankCounters SimBusRunner::bank_counters() const {
  std::lock_guard lock(mutex_);
  return bank_.counters();
}

RunnerCounters SimBusRunner::counters() const {
  std::lock_guard lock(mutex_);
  return counters_;
}

void SimBusRunner::with_bank(const std::function<void(MotorBank& bank, int64_t now_ns)>& fn) {
  std::lock_guard lock(mutex_);
  const int64_t now = monotonic_ns();
  bank_.advance(now);
  fn(bank_, now);
}

}  // namespace egomi::can::dm
