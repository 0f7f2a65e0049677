// The online memory: frame/pose pairing and keyframe slots (online_memory.hpp).
#include "sparks_svc/online_memory.hpp"

#include <cmath>

namespace egomi::sparks {

OnlineMemory::OnlineMemory(const ServiceConfig& config, StepHandler on_step)
    : config_(config),
      on_step_(std::move(on_step)),
      selector_(config.params),
      poses_(64),
      store_(static_cast<std::size_t>(config.params.lookback_L + 1 + config.params.keyframes_K),
             config.keyframe_max_width_px, config.keyframe_max_height_px),
      ring_slots_(static_cast<std::size_t>(config.params.lookback_L + 1)) {}

void OnlineMemory::on_pose(int64_t stamp_ns, const HeadView& view) {
  poses_.add(stamp_ns, view);
  if (pending_ && poses_.covers(store_[current_slot_].stamp_ns)) step_pending();
}

bool OnlineMemory::on_frame(const uint8_t* data, std::size_t data_bytes, int width_px, int height_px,
                            std::size_t step_bytes, uint8_t encoding, int64_t stamp_ns, uint32_t seq,
                            std::string* error) {
  if (have_frame_ && stamp_ns <= last_frame_ns_) {
    ++counters_.stale_frame;
    if (error != nullptr) *error = "stamp " + std::to_string(stamp_ns) + " not after the previous frame's";
    return false;
  }
  if (pending_) step_pending();  // its pose never came: step it with what there is
  const std::size_t slot = static_cast<std::size_t>(selector_.steps()) % ring_slots_;
  if (!store_.store(slot, data, data_bytes, width_px, height_px, step_bytes, encoding, error)) {
    ++counters_.bad_image;
    return false;
  }
  StoredFrame& f = store_[slot];
  f.stamp_ns = stamp_ns;
  f.source_seq = seq;
  f.step = -1;
  have_frame_ = true;
  last_frame_ns_ = stamp_ns;
  current_slot_ = slot;
  pending_ = true;
  if (poses_.covers(stamp_ns)) step_pending();
  return true;
}

bool OnlineMemory::flush() {
  if (!pending_) return false;
  step_pending();
  return true;
}

void OnlineMemory::step_pending() {
  pending_ = false;
  StoredFrame& f = store_[current_slot_];
  const auto skew_ns = static_cast<int64_t>(std::llround(config_.max_pose_skew_s * 1e9));
  const std::optional<HeadView> view = poses_.nearest(f.stamp_ns, skew_ns);
  if (!view) {
    ++counters_.no_pose;
    f.view = HeadView::missing();
  } else {
    if (!view->finite()) ++counters_.non_finite_pose;
    f.view = *view;
  }
  f.step = selector_.step(f.view);
  ++counters_.steps;
  const auto memory = selector_.keyframes();
  const std::size_t first_kf = ring_slots_;
  const auto K = static_cast<std::size_t>(config_.params.keyframes_K);
  bool stored = false;  // a keyframe that left and came back may still have its slot
  for (std::size_t s = first_kf; s < first_kf + K; ++s) stored = stored || store_[s].step == selector_.last_inserted();
  if (selector_.last_inserted() >= 0) ++counters_.inserted;
  if (selector_.last_inserted() >= 0 && !stored) {
    // The slot of a keyframe no longer in the memory (or an empty one) takes the new frame.
    for (std::size_t s = first_kf; s < first_kf + K; ++s) {
      bool held = false;
      for (const Keyframe& k : memory) held = held || (store_[s].step == k.step);
      if (!held) {
        store_.copy(static_cast<std::size_t>(selector_.last_inserted()) % ring_slots_, s);
        break;
      }
    }
  }
  count_ = static_cast<int>(memory.size());
  for (std::size_t i = 0; i < memory.size(); ++i) {
    for (std::size_t s = first_kf; s < first_kf + K; ++s) {
      if (store_[s].step == memory[i].step) order_[i] = s;
    }
  }
  if (on_step_) on_step_(*this);
}

}  // namespace egomi::sparks
