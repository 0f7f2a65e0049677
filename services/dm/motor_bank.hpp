// The motors of one simulated bus behind one bus timeline: routes each frame seen on the bus
// to the motor it addresses, times the replies as a real bus would, and injects the faults
// tests need (motor fault codes, missing replies, garbage frames). Pure: frames and
// CLOCK_MONOTONIC times in, timed frames out; SimBusRunner puts it on a CanBus.
//
// Timing (bus_timing.hpp): every frame seen occupies the bus from when it arrived (or when
// the bus is next free) for its bit time; the motor acts on a command when its last bit is
// in; the reply is ready reply_latency_s later and goes on the bus when it is free, so it is
// due no earlier than arrival + command time + reply time, and replies queue behind each
// other. TimedFrame::send_ns is when the reply's last bit would be on the wire: the runner
// sends it then. send_ns never decreases across calls.
//
// Not thread-safe: SimBusRunner serialises every call under its lock. now_ns passed to
// handle() and advance() must not decrease.
#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "services/dm/bus_timing.hpp"
#include "services/dm/simulated_motor.hpp"

namespace egomi::can::dm {

struct BankOptions {
  std::vector<MotorConfig> motors;
  int64_t bitrate_bps = 1'000'000;
  BitTiming timing = BitTiming::kExact;
  double reply_latency_s = 0.0;  // the motor's processing time before it starts its reply
  uint32_t seed = 1;             // drop rates and garbage bytes
};

struct TimedFrame {
  int64_t send_ns = 0;  // CLOCK_MONOTONIC
  CanFrame frame;
};

struct BankCounters {
  uint64_t frames_seen = 0;     // every frame handed to handle()
  uint64_t not_addressed = 0;   // frames no motor of the bank listens to
  uint64_t replies = 0;         // replies scheduled
  uint64_t replies_dropped = 0; // replies suppressed by drop injection
  uint64_t garbage_frames = 0;
};

// Kinds of garbage frame, emitted in this order, cycling.
enum class GarbageKind {
  kRandomOnMasterId,  // 8 random bytes on a motor's master id (decodes as nonsense feedback)
  kWrongLength,       // 1-7 random bytes on a motor's master id
  kUnknownId,         // 8 random bytes on an id nothing in the bank uses (0x600-0x6FF)
};

class MotorBank {
 public:
  explicit MotorBank(BankOptions options, int64_t start_ns = 0);

  // A frame seen on the bus at now_ns: the timed reply, if any (at most one per frame).
  std::vector<TimedFrame> handle(const CanFrame& frame, int64_t now_ns);
  // Advances every motor (dynamics, command timeouts) to now_ns.
  void advance(int64_t now_ns);

  // Fault injection. `id` is a motor id (ESC_ID); false when the bank has no such motor.
  bool inject_fault(uint16_t id, uint8_t code, int64_t now_ns);
  bool clear_error(uint16_t id, int64_t now_ns);
  bool drop_next_replies(uint16_t id, int n);
  bool set_drop_rate(uint16_t id, double fraction);  // each reply is dropped with this probability
  // Every motor: faults cleared (disabled), no drops.
  void clear_injections(int64_t now_ns);
  // n garbage frames, ready at now_ns, cycling through GarbageKind.
  std::vector<TimedFrame> garbage(int n, int64_t now_ns);

  std::vector<MotorStatus> status() const;
  std::optional<MotorStatus> status(uint16_t id) const;
  SimulatedMotor* motor(uint16_t id);
  std::size_t size() const { return motors_.size(); }
  const BankCounters& counters() const { return counters_; }
  const BusTimeline& timeline() const { return timeline_; }

 private:
  struct Slot {
    SimulatedMotor motor;
    int drop_next = 0;
    double drop_rate = 0.0;
    uint64_t replies = 0;
    uint64_t dropped = 0;
  };
  Slot* slot(uint16_t id);
  const Slot* slot(uint16_t id) const;
  bool should_drop(Slot& s);
  uint32_t garbage_master_id();

  BankOptions options_;
  std::vector<Slot> motors_;
  BusTimeline timeline_;
  BankCounters counters_;
  std::mt19937 rng_;
  int64_t latency_ns_ = 0;
  uint64_t garbage_index_ = 0;
};

}  // namespace egomi::can::dm
