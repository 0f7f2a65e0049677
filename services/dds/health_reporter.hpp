// Publishes the process's Health message (topic `health`) at a fixed period, and pings the
// systemd watchdog only while no registered loop has stalled: a hung control loop stops
// the pings and systemd restarts the service.
//
// Threading: runs its own thread; loops(), errors(), set_state() and set_message() are safe
// from any thread.
#pragma once

#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "egomi_msgs/Health.h"
#include "services/core/error_counters.hpp"
#include "services/core/loop_monitor.hpp"
#include "services/core/systemd_notify.hpp"
#include "services/dds/writer.hpp"

namespace egomi::dds {

class HealthReporter {
 public:
  HealthReporter(std::shared_ptr<Participant> participant, std::string service,
                 double period_s, const SystemdNotifier& notifier);
  ~HealthReporter();
  HealthReporter(const HealthReporter&) = delete;
  HealthReporter& operator=(const HealthReporter&) = delete;

  // A loop to report; the reference stays valid for the reporter's lifetime.
  LoopMonitor& add_loop(const std::string& name, double target_rate_hz, double stall_s);
  ErrorCounters& errors() { return errors_; }
  void set_state(egomi::msg::LifecycleState state);
  egomi::msg::LifecycleState state() const;
  void set_message(const std::string& message);

  // Builds and publishes one Health message now (also used by the thread).
  egomi::msg::Health publish_now();

 private:
  void run();

  Writer<egomi::msg::Health> writer_;
  const std::string service_;
  const double period_s_;
  const SystemdNotifier& notifier_;
  const int64_t start_mono_ns_;
  ErrorCounters errors_;
  mutable std::mutex mutex_;
  std::deque<LoopMonitor> loops_;  // deque: stable references
  egomi::msg::LifecycleState state_ = egomi::msg::LIFECYCLE_UNCONFIGURED;
  std::string message_;
  uint32_t seq_ = 0;
  bool stop_ = false;
  std::condition_variable cv_;
  std::thread thread_;
};

}  // namespace egomi::dds
