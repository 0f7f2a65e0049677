// KeyframeSelector: the SPARKS keyframe memory over a stream of head views, one step per
// head frame (docs/sparks.md). At step t, over the lookback window of the L previous steps:
//
//   1. every valid frame tau in the window gets J(tau) (score_terms.hpp);
//   2. a frame is *diverse* when, against every keyframe already in the memory and against
//      the current frame t, its forward axis is more than alpha * FOV away or its position
//      more than delta away;
//   3. candidates are the diverse frames newer than the newest keyframe (so the memory is a
//      FIFO in time order and an evicted frame never comes back); the one with the highest
//      J (ties: the most recent) enters: at most one per step. A full memory evicts its
//      oldest keyframe. Keyframes stay until evicted, also once they are older than the
//      window (that is what remembers a view after the head turned away);
//   4. the current frame then enters the window (it is a candidate from step t+1 on).
//
// A non-finite view (a missing or NaN pose) is skipped: counted, not a candidate, no
// selection at that step, and the memory is unchanged; the step index still advances so that
// indices stay frame indices. Before any keyframe qualifies (e.g. a still head) the memory
// is empty.
//
// Cost: O(L * K) per step with L + K entries preallocated at construction; step() never
// allocates. Offline and online use this same class (index_episode.hpp).
//
// Threading: not synchronised; one owner.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "sparks_svc/head_view.hpp"
#include "sparks_svc/sparks_params.hpp"

namespace egomi::sparks {

struct Keyframe {
  int64_t step = -1;   // step index (frame index) of the frame it was taken from
  float score = 0.0f;  // J(tau) at the step it entered the memory
  HeadView view;
};

class KeyframeSelector {
 public:
  // Throws std::invalid_argument with validate()'s message on bad parameters.
  explicit KeyframeSelector(const SparksParams& params);

  // One step with the current frame's head view. Returns the step index it was given.
  int64_t step(const HeadView& view);

  // The memory after the last step, oldest frame (lowest step index) first; at most K.
  std::span<const Keyframe> keyframes() const { return {sorted_.data(), static_cast<std::size_t>(count_)}; }
  // The step index of the frame that entered at the last step, or -1 when none did.
  int64_t last_inserted() const { return last_inserted_; }
  int64_t steps() const { return next_step_; }
  uint64_t skipped_non_finite() const { return skipped_; }
  const SparksParams& params() const { return params_; }
  // Memory held: the object and its window ring (fixed at construction).
  std::size_t bytes_allocated() const { return sizeof(*this) + window_.capacity() * sizeof(Entry); }
  void reset();

  // J(tau) and its terms for a past frame still in the window, against the view `current`
  // at step `now` (for tests and diagnostics; not used by step()).
  struct Score {
    double novelty = 0, recency = 0, smoothness = 0, total = 0;
  };
  bool score_of(int64_t tau, const HeadView& current, int64_t now, Score* out) const;

 private:
  struct Entry {
    int64_t step = -1;  // -1: empty or a skipped frame
    Eigen::Vector3d forward_W;
    Eigen::Vector3d p_WH;
    Eigen::Quaterniond q_WH;
    double rho = 0.0;   // smoothness term, fixed once the frame is known
  };
  bool diverse_from(const Eigen::Vector3d& f, const Eigen::Vector3d& p, const Eigen::Vector3d& f_ref,
                    const Eigen::Vector3d& p_ref) const;
  void sort_memory();

  SparksParams params_;
  double cos_diversity_ = 0.0;    // cos(alpha * FOV)
  double delta_sq_ = 0.0;
  std::vector<Entry> window_;     // ring of L entries, entry of step s at s % L
  std::array<Keyframe, kMaxKeyframesK> fifo_{};    // insertion order, fifo_[head_] oldest
  std::array<Keyframe, kMaxKeyframesK> sorted_{};  // by step
  int head_ = 0;
  int count_ = 0;
  int64_t next_step_ = 0;
  int64_t last_inserted_ = -1;
  int64_t newest_keyframe_ = -1;  // step of the newest frame that ever entered
  uint64_t skipped_ = 0;
  bool have_last_forward_ = false;
  Eigen::Vector3d last_forward_W_ = Eigen::Vector3d::UnitX();
};

}  // namespace egomi::sparks
