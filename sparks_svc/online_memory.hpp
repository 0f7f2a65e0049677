// OnlineMemory: the online SPARKS memory of the service without DDS. Head frames and head
// poses arrive separately (camera/head, state/ee); each frame is downscaled into a ring of
// L + 1 preallocated slots and stepped through the KeyframeSelector with the pose sample
// nearest its capture stamp; a frame that enters the memory is copied into one of K
// keyframe slots, so keyframes outlive the window. Nothing is allocated after construction.
//
// Pairing: a frame waits (pending) until a pose at or after its stamp has arrived, then takes
// the nearest sample within max_pose_skew_s; when the next frame arrives first, the pending
// one is stepped with what there is. A frame without a pose within the skew is stepped as
// a skipped (missing) view and counted as no_pose; a NaN pose is counted as non_finite_pose.
// Both keep the step index equal to the frame count, so the memory equals index_episode()
// on the same stream of views.
//
// Threading: not synchronised; the service calls it under one mutex. `on_step` runs inside
// on_frame/on_pose, after each step.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>

#include "sparks_svc/frame_store.hpp"
#include "sparks_svc/keyframe_selector.hpp"
#include "sparks_svc/pose_history.hpp"
#include "sparks_svc/sparks_config.hpp"

namespace egomi::sparks {

class OnlineMemory {
 public:
  using StepHandler = std::function<void(const OnlineMemory&)>;
  struct Counters {
    uint64_t steps = 0;
    uint64_t no_pose = 0;
    uint64_t non_finite_pose = 0;
    uint64_t bad_image = 0;
    uint64_t stale_frame = 0;  // stamp not after the previous frame's (a repeat, a replay)
    uint64_t inserted = 0;
  };

  // Throws std::invalid_argument on bad selection parameters.
  OnlineMemory(const ServiceConfig& config, StepHandler on_step);

  void on_pose(int64_t stamp_ns, const HeadView& view);
  // False (and *error) when the image is malformed (bad_image) or its stamp is not after the
  // previous frame's (stale_frame): counted, not stepped.
  bool on_frame(const uint8_t* data, std::size_t data_bytes, int width_px, int height_px,
                std::size_t step_bytes, uint8_t encoding, int64_t stamp_ns, uint32_t seq,
                std::string* error);
  // Steps a pending frame now (end of stream); true when there was one.
  bool flush();

  // The memory after the last step, oldest first.
  int keyframe_count() const { return count_; }
  const StoredFrame& keyframe(int i) const { return store_[order_[static_cast<std::size_t>(i)]]; }
  float keyframe_score(int i) const { return selector_.keyframes()[static_cast<std::size_t>(i)].score; }
  // The frame of the last step.
  const StoredFrame& current() const { return store_[current_slot_]; }
  const Counters& counters() const { return counters_; }
  const KeyframeSelector& selector() const { return selector_; }
  std::size_t bytes_allocated() const { return store_.bytes_allocated(); }

 private:
  void step_pending();

  ServiceConfig config_;
  StepHandler on_step_;
  KeyframeSelector selector_;
  PoseHistory poses_;
  FrameStore store_;           // L + 1 ring slots, then K keyframe slots
  std::size_t ring_slots_;
  bool pending_ = false;
  bool have_frame_ = false;
  int64_t last_frame_ns_ = 0;
  std::size_t current_slot_ = 0;
  std::array<std::size_t, kMaxKeyframesK> order_{};
  int count_ = 0;
  Counters counters_;
};

}  // namespace egomi::sparks
