// SparksService (egomi_sparks_svc): the online SPARKS keyframe memory on DDS.
//
// In:  camera/head (ImageHd, image QoS), state/ee (EeState, sensor QoS; the head camera
//      pose X_WH at ee[20..28] in the configured rot6d layout; another layout is counted
//      as state_layout_mismatch and ignored).
// Out: sparks/keyframes (KeyframeSet, image QoS, zero-copy loan) once per stepped head
//      frame: the memory after that step, oldest first, each keyframe downscaled to fit
//      320x240 with its stamp, camera seq, pose X_WC and score. Before any keyframe
//      qualifies (a still head) count is 0.
// Health counters: no_pose, non_finite_pose, bad_image, stale_frame (a frame whose stamp
//      is not after the previous one: a repeat is not a new step), state_layout_mismatch,
//      keyframes_inserted, write_failed; loop "step" (latency of one step and publish).
//
// Threading: the two reader callbacks share one mutex around OnlineMemory and the writer.
#pragma once

#include <mutex>
#include <optional>

#include "services/dds/service_main.hpp"
#include "sparks_svc/sparks_config.hpp"

namespace egomi::sparks {

class SparksService final : public dds::Service {
 public:
  void configure(const config::Section& section) override;
  int run(dds::Node& node, ShutdownSignal& shutdown) override;

 private:
  ServiceConfig config_;
};

}  // namespace egomi::sparks
