// Watches one simulated CAN bus (the userspace UDP bus the motor simulators serve) from the
// test: every MIT command frame the driver sends to one of the chain's motors, stamped on
// arrival with CLOCK_MONOTONIC, decoded to tell damping (kp = 0) from position control.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "services/can/can_bus.hpp"

namespace egomi::testing {

struct CommandFrame {
  int64_t receive_mono_ns = 0;
  uint32_t motor_id = 0;
  double kp = 0.0;
};

class BusWatch {
 public:
  BusWatch(const std::string& bus_url, std::set<uint32_t> motor_ids);
  ~BusWatch();

  // The first frame after t_mono_ns in which every motor of the chain is damped (each
  // motor's first kp = 0 frame after t), as the time of the last of them.
  std::optional<int64_t> all_damped_after(int64_t t_mono_ns) const;
  // MIT frames with kp > 0 (position control) received after t_mono_ns.
  std::size_t controlled_after(int64_t t_mono_ns) const;
  const std::string& url() const { return url_; }

 private:
  void run();
  std::string url_;
  std::set<uint32_t> ids_;
  std::unique_ptr<can::CanBus> bus_;
  mutable std::mutex mutex_;
  std::vector<CommandFrame> frames_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace egomi::testing
