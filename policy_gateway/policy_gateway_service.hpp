// The policy_gateway service: latest images, keyframes and state/ee in; observations to a
// remote openpi π0 server on an inference thread; ensembled absolute targets out at the
// control rate on the run() thread, which never waits on the network.
//
// Inputs (readers, Fast DDS listener threads): camera/{head,wrist_left,wrist_right} and
// sparks/keyframes are resized-with-pad on arrival; state/ee is kept as it came (a frame of
// the wrong rot6d layout is rejected: "state_layout_mismatch"); policy/prompt (latched):
// the newest prompt received replaces observation.prompt in every later observation.
// Inference thread: connect (capped exponential backoff), then send the freshest
// observation as soon as the previous reply arrived (or at inference.max_rate_hz); an
// observation whose inputs are too old or too far apart is not sent ("stale_observation",
// "skewed_observation", "missing_input"); replies are decoded strictly (rejected chunks
// counted "rejected_<reason>"), mapped to absolute world-frame targets with the state the
// observation carried and indexed by absolute time.
// Control thread: ticks at absolute multiples of 1/rate_hz (CLOCK_REALTIME), ensembles,
// publishes target/ee (stamp = tick time) and gripper/{left,right}/command. Before the
// first chunk nothing is published; starved ticks repeat the last target, then hold.
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "policy_gateway/gateway_config.hpp"
#include "policy_gateway/image_preprocessor.hpp"
#include "policy_gateway/robot_readiness.hpp"
#include "policy_gateway/temporal_ensembler.hpp"
#include "services/dds/service_main.hpp"
#include "services/math/ee_vector.hpp"

namespace egomi::gateway {

class PolicyGatewayService final : public dds::Service {
 public:
  void configure(const config::Section& section) override;
  int run(dds::Node& node, ShutdownSignal& shutdown) override;

 private:
  // One preprocessed image input (a camera or a keyframe), guarded by its own mutex.
  struct ImageSlot {
    std::string key;
    std::mutex mutex;
    std::optional<ImagePreprocessor> preprocessor;
    std::vector<uint8_t> bytes;
    int64_t stamp_ns = 0;
  };
  struct StateSlot {
    std::mutex mutex;
    math::EeVector ee_W = math::EeVector::Zero();
    int64_t stamp_ns = 0;
    uint64_t seq = 0;  // local count of accepted samples, 0 before the first
  };

  void inference_loop(dds::Node& node, ShutdownSignal& shutdown);
  // Snapshot of the inputs; returns false (and counts why) when they are not sendable.
  bool assemble(dds::Node& node, uint64_t& last_state_seq, math::EeVector& state_W,
                int64_t& state_stamp_ns, std::vector<std::vector<uint8_t>>& images);
  void control_loop(dds::Node& node, ShutdownSignal& shutdown);

  GatewayConfig config_;
  std::vector<std::unique_ptr<ImageSlot>> cameras_;    // head, wrist_left, wrist_right (configured)
  std::vector<std::unique_ptr<ImageSlot>> keyframes_;  // newest keyframes, oldest first
  int64_t keyframe_set_stamp_ns_ = 0;
  StateSlot state_;
  std::mutex prompt_mutex_;
  std::string prompt_;  // observation.prompt until a policy/prompt sample arrives
  std::mutex ensembler_mutex_;
  std::optional<TemporalEnsembler> ensembler_;
  std::optional<RobotReadiness> readiness_;
};

}  // namespace egomi::gateway
