// The 2F-85 simulator: a Modbus RTU slave on a pseudo-terminal that answers FC03/FC04 at
// 0x07D0, FC16 at 0x03E8 and FC23 with a GripperModel behind it. Replies are delayed by the
// time the request and reply would take on a real line at `baud` (8N1, 10 bits a byte) plus
// a turnaround, so bus timing on the pty is that of the real bus. Requests for another
// slave id are ignored, frames with a bad CRC are dropped (both counted).
//
// Fault injection for tests, deterministic (the next N replies) or random (seeded rates):
// replies with a corrupted CRC, no reply at all (silent frames), replies from another slave
// id; unplug() closes the pty (the driver's descriptor fails with EIO and the link
// disappears), replug() opens a new one behind the same link.
//
// Every frame received is recorded with its arrival time, so tests compare the driver's
// wire bytes with the manual's frames.
//
// Threading: a thread of its own serves the pty; every public method is safe from any
// thread. Throws std::runtime_error (errno text) when the pty cannot be created.
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "gripper_driver/gripper_model.hpp"
#include "gripper_driver/modbus_rtu.hpp"
#include "gripper_driver/pty_pair.hpp"

namespace egomi::gripper {

struct SimulatorOptions {
  GripperModelOptions model;
  uint8_t slave = 9;
  int baud = 115200;
  double turnaround_s = 0.0005;
  std::string link_path;          // stable symlink to the pty slave ("" for none)
  double crc_error_rate = 0.0;    // probability a reply goes out with a bad CRC
  double silent_rate = 0.0;       // probability a request gets no reply
  uint32_t seed = 1;
};

struct ReceivedFrame {
  int64_t mono_ns = 0;            // when the frame was complete
  int64_t real_ns = 0;
  int64_t reply_mono_ns = 0;      // taken just before the reply was written (0: no reply)
  Bytes bytes;
  bool crc_ok = true;
  std::optional<CommandRegisters> command;  // set for writes to 0x03E8 that were applied
};

struct SimulatorCounters {
  uint64_t requests = 0;
  uint64_t bad_crc_requests = 0;
  uint64_t other_slave_requests = 0;
  uint64_t corrupted_replies = 0;
  uint64_t silent_requests = 0;
  uint64_t wrong_slave_replies = 0;
};

class GripperSimulator {
 public:
  explicit GripperSimulator(SimulatorOptions options);
  ~GripperSimulator();
  GripperSimulator(const GripperSimulator&) = delete;
  GripperSimulator& operator=(const GripperSimulator&) = delete;

  // The device path a driver opens (the link, or /dev/pts/N).
  std::string device_path() const;

  std::vector<ReceivedFrame> frames() const;
  void clear_frames();
  SimulatorCounters counters() const;
  StatusRegisters status();
  CommandRegisters command() const;

  void inject_fault(uint8_t gflt);
  void clear_fault();
  void set_object_raw(std::optional<uint8_t> object_raw);
  void corrupt_next_replies(int n) { corrupt_next_ = n; }
  void silence_next_requests(int n) { silent_next_ = n; }
  void wrong_slave_next_replies(int n) { wrong_slave_next_ = n; }
  void unplug();
  void replug();
  // The gripper loses power and comes back: not activated, fingers where they were.
  void power_cycle();

 private:
  void serve();
  void handle(const RtuRequest& request, std::size_t request_length, int64_t arrived_ns);
  void write_reply(Bytes reply, std::size_t request_length, int64_t arrived_ns);
  double now_s() const;

  SimulatorOptions options_;
  mutable std::mutex mutex_;      // model_, frames_, counters_, pty_, rng_
  GripperModel model_;
  PtyPair pty_;
  std::vector<ReceivedFrame> frames_;
  int64_t reply_mono_ns_ = 0;     // of the request being handled, set by write_reply()
  SimulatorCounters counters_;
  std::mt19937 rng_;
  std::atomic<int> corrupt_next_{0};
  std::atomic<int> silent_next_{0};
  std::atomic<int> wrong_slave_next_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace egomi::gripper
