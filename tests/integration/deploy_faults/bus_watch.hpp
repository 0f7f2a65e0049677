// Watches one simulated CAN bus (the userspace UDP bus the motor simulators serve) from the
// test: every MIT command frame the driver sends to one of the chain's motors, decoded to tell
// damping (kp = 0) from position control, and every feedback frame a motor sends on its master
// id, decoded for its state; all stamped on arrival with CLOCK_MONOTONIC.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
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

struct FaultReply {
  int64_t receive_mono_ns = 0;
  uint32_t motor_id = 0;
  uint8_t state = 0;  // can::dm::MotorState code
};

class BusWatch {
 public:
  // master_by_motor: each motor's CAN id and the master id its feedback arrives on.
  BusWatch(const std::string& bus_url, std::map<uint32_t, uint32_t> master_by_motor);
  ~BusWatch();

  // The first frame after t_mono_ns in which every motor of the chain is damped (each
  // motor's first kp = 0 frame after t), as the time of the last of them.
  std::optional<int64_t> all_damped_after(int64_t t_mono_ns) const;
  // The first damping frame (kp = 0) to any motor of the chain after t_mono_ns.
  std::optional<int64_t> first_damped_after(int64_t t_mono_ns) const;
  // MIT frames with kp > 0 (position control) received after t_mono_ns.
  std::size_t controlled_after(int64_t t_mono_ns) const;
  // The most position-control frames any one motor got in (from_mono_ns, to_mono_ns]: the
  // control cycles the chain ran in that span.
  std::size_t cycles_controlled_between(int64_t from_mono_ns, int64_t to_mono_ns) const;
  // The first feedback frame after t_mono_ns whose state is a fault.
  std::optional<FaultReply> first_fault_reply_after(int64_t t_mono_ns) const;
  const std::string& url() const { return url_; }

 private:
  void run();
  std::string url_;
  std::map<uint32_t, uint32_t> master_by_motor_;
  std::map<uint32_t, uint32_t> motor_by_master_;
  std::unique_ptr<can::CanBus> bus_;
  mutable std::mutex mutex_;
  std::vector<CommandFrame> frames_;
  std::vector<FaultReply> faults_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace egomi::testing
