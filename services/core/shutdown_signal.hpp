// Orderly shutdown on SIGINT/SIGTERM (systemd's stop signal).
//
// Construct it first thing in main, before any thread exists (Fast DDS starts threads when
// a participant is created): it blocks both signals in the calling thread, so every later
// thread inherits the mask and only this object's watcher thread receives them. A service
// then tears DDS down by destroying its node normally, which leaves nothing in /dev/shm.
#pragma once

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace egomi {

class ShutdownSignal {
 public:
  ShutdownSignal();
  ~ShutdownSignal();
  ShutdownSignal(const ShutdownSignal&) = delete;
  ShutdownSignal& operator=(const ShutdownSignal&) = delete;

  // True once SIGINT or SIGTERM arrived or request() was called. Any thread.
  bool requested() const { return requested_.load(std::memory_order_acquire); }

  // Blocks up to timeout_s; returns requested(). Any thread.
  bool wait_for(double timeout_s);

  // Requests shutdown from inside the process (e.g. a fatal fault). Any thread.
  void request();

  // The signal number that triggered the shutdown, 0 when requested internally or not yet.
  int signal_number() const { return signal_.load(); }

 private:
  void watch();

  std::atomic<bool> requested_{false};
  std::atomic<bool> stop_watcher_{false};
  std::atomic<int> signal_{0};
  std::mutex mutex_;
  std::condition_variable cv_;
  std::thread watcher_;
};

}  // namespace egomi
