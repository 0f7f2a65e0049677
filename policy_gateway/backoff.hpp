// Capped exponential backoff between reconnects to the policy server: initial, 2x, 4x ...
// up to max. Not thread-safe (owned by the inference thread).
#pragma once

namespace egomi::gateway {

class Backoff {
 public:
  Backoff(double initial_s, double max_s) : initial_s_(initial_s), max_s_(max_s) {}
  // The delay before the next attempt, in seconds; the one after is twice as long (capped).
  double next_s();
  // After a successful connection: the next delay is initial_s again.
  void reset() { attempts_ = 0; }

 private:
  double initial_s_;
  double max_s_;
  int attempts_ = 0;
};

}  // namespace egomi::gateway
