// Implementation of HealthReporter.
#include "services/dds/health_reporter.hpp"

#include <unistd.h>

#include <algorithm>
#include <climits>

#include "services/core/clock.hpp"
#include "services/dds/topics.hpp"

namespace egomi::dds {

namespace {

std::string hostname() {
  char buf[HOST_NAME_MAX + 1] = {};
  if (gethostname(buf, sizeof(buf) - 1) != 0) return "unknown";
  return buf;
}

// The bounds of Health.idl's sequences.
constexpr std::size_t kMaxLoops = 8;
constexpr std::size_t kMaxErrorReasons = 64;

std::string clipped(const std::string& s, std::size_t max) {
  return s.size() <= max ? s : s.substr(0, max);
}

}  // namespace

HealthReporter::HealthReporter(std::shared_ptr<Participant> participant, std::string service,
                               double period_s, const SystemdNotifier& notifier)
    : writer_(std::move(participant), std::string(topics::kHealth), QosProfile::kSensor),
      service_(std::move(service)),
      period_s_(period_s),
      notifier_(notifier),
      start_mono_ns_(monotonic_ns()) {
  thread_ = std::thread([this] { run(); });
}

HealthReporter::~HealthReporter() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

LoopMonitor& HealthReporter::add_loop(const std::string& name, double target_rate_hz,
                                      double stall_s) {
  std::lock_guard lock(mutex_);
  return loops_.emplace_back(name, target_rate_hz, stall_s);
}

void HealthReporter::set_state(egomi::msg::LifecycleState state) {
  std::lock_guard lock(mutex_);
  state_ = state;
}

egomi::msg::LifecycleState HealthReporter::state() const {
  std::lock_guard lock(mutex_);
  return state_;
}

void HealthReporter::set_message(const std::string& message) {
  std::lock_guard lock(mutex_);
  message_ = message;
}

egomi::msg::Health HealthReporter::publish_now() {
  egomi::msg::Health h;
  h.stamp_ns(realtime_ns());
  h.service(clipped(service_, 48));
  h.host(clipped(hostname(), 64));
  h.pid(static_cast<int32_t>(getpid()));
  h.uptime_s(ns_to_s(monotonic_ns() - start_mono_ns_));
  {
    std::lock_guard lock(mutex_);
    h.seq(seq_++);
    h.state(state_);
    h.message(clipped(message_, 160));
    for (auto& loop : loops_) {
      if (h.loops().size() >= kMaxLoops) break;
      const LoopSnapshot s = loop.snapshot();
      egomi::msg::LoopStats out;
      out.name(clipped(s.name, 32));
      out.rate_hz(static_cast<float>(s.rate_hz));
      out.target_rate_hz(static_cast<float>(s.target_rate_hz));
      out.latency_p50_ms(static_cast<float>(s.latency_p50_ms));
      out.latency_p99_ms(static_cast<float>(s.latency_p99_ms));
      out.latency_max_ms(static_cast<float>(s.latency_max_ms));
      out.iterations(s.iterations);
      out.overruns(s.overruns);
      h.loops().push_back(out);
    }
  }
  for (const auto& [reason, count] : errors_.snapshot()) {
    if (h.errors().size() >= kMaxErrorReasons) break;
    egomi::msg::ErrorCounter c;
    c.reason(clipped(reason, 48));
    c.count(count);
    h.errors().push_back(c);
  }
  writer_.write(h);
  return h;
}

void HealthReporter::run() {
  // Ping the watchdog at least twice per WatchdogSec, publish health every period_s_.
  double tick_s = period_s_;
  if (const auto wd = notifier_.watchdog_period_s()) tick_s = std::min(tick_s, *wd / 2.0);
  int64_t next_health_ns = monotonic_ns();
  std::unique_lock lock(mutex_);
  while (!stop_) {
    lock.unlock();
    const int64_t now = monotonic_ns();
    if (now >= next_health_ns) {
      publish_now();
      next_health_ns = now + s_to_ns(period_s_);
    }
    bool any_stalled = false;
    {
      std::lock_guard guard(mutex_);
      for (const auto& loop : loops_) any_stalled = any_stalled || loop.stalled(now);
    }
    if (!any_stalled) notifier_.watchdog_ping();
    lock.lock();
    cv_.wait_for(lock, std::chrono::duration<double>(tick_s), [this] { return stop_; });
  }
}

}  // namespace egomi::dds
