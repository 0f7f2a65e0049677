// Counters of rejected inputs and faults, by reason, for the health topic.
//
// Register reasons once (counter("nan_target")) and keep the returned reference: counting
// is then one relaxed atomic increment, safe from any thread and free of allocation.
#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace egomi {

class ErrorCounters {
 public:
  class Counter {
   public:
    void increment(uint64_t n = 1) { value_.fetch_add(n, std::memory_order_relaxed); }
    uint64_t value() const { return value_.load(std::memory_order_relaxed); }

   private:
    std::atomic<uint64_t> value_{0};
  };

  // The counter for `reason`, created on first use. The reference stays valid for the
  // lifetime of this object. Any thread.
  Counter& counter(const std::string& reason);

  // Increments the counter for `reason` (a lookup under a lock; prefer counter() in loops).
  void count(const std::string& reason, uint64_t n = 1) { counter(reason).increment(n); }

  // All reasons with their counts, in registration order. Any thread.
  std::vector<std::pair<std::string, uint64_t>> snapshot() const;

 private:
  mutable std::mutex mutex_;
  std::deque<std::pair<std::string, Counter>> counters_;  // deque: stable references
};

}  // namespace egomi
