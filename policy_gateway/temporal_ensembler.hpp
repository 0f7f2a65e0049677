// Temporal ensembling of overlapping action chunks at the control rate (PROTOCOLS.md §2).
//
// Each chunk holds absolute world-frame samples; action k is meant for the absolute time
// t0 + k * dt (t0 = the stamp of the state the observation carried). At a tick for time t,
// every chunk with an action within dt/2 of t contributes (nearest step, k >= 0), oldest
// chunk first, and the result is
//   kAct:    weights w_i = exp(-m i), i = 0 for the oldest (ACT: the oldest weighs most);
//   kLatest: the newest chunk only;
//   kBlend:  LeRobot's f(old, new) = old_weight * old + (1 - old_weight) * new, folded from
//            the oldest chunk to the newest.
// Poses are averaged SE(3)-correctly (math::weighted_se3_mean: linear positions, chordal
// rotations), grippers linearly. Actions for times already past are never used: chunks
// whose last action is past are dropped, and a chunk only contributes the step for t.
//
// The tick also gives the target's twist (services/math/ee_twist.hpp): the constant rate that
// carries the ensembled target at t onto the ensembled target at t + dt over the same chunks,
// so ik_svc can solve for where the target will be (latency compensation). Zero when nothing
// covers t + dt, while starved and while holding.
//
// Before the first chunk: kNoTarget (nothing to publish). When no chunk covers t: the last
// target is held and the tick is kStarved; once starved for longer than hold_after_s, the
// output switches to kHold and holds the measured sample given to tick() at that moment.
//
// Threading: not thread-safe; the gateway guards it with a mutex held only for add/tick.
// tick() never throws (a degenerate rotation mean falls back to the newest chunk's pose
// and is counted in degenerate_means()).
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "services/math/ee_twist.hpp"
#include "services/math/ee_vector.hpp"

namespace egomi::gateway {

enum class EnsembleMode { kAct, kLatest, kBlend };

struct EnsemblerOptions {
  EnsembleMode mode = EnsembleMode::kAct;
  double act_m = 0.01;           // ACT's k in exp(-k i)
  double blend_old_weight = 0.3; // f(old, new) = 0.3 old + 0.7 new
  double hold_after_s = 0.5;     // starved this long: command a hold
  std::size_t max_chunks = 64;   // oldest dropped beyond this
};

struct ActionChunk {
  int64_t t0_ns = 0;                         // time of action 0 (observation state stamp)
  int64_t dt_ns = 40'000'000;                // step period
  int64_t observation_stamp_ns = 0;
  std::vector<math::EeSample> samples_W;     // absolute, world frame
};

enum class TickStatus { kNoTarget, kOk, kStarved, kHold };

struct TickResult {
  TickStatus status = TickStatus::kNoTarget;
  math::EeSample target_W;
  math::EeTwist twist_W;             // d/dt of target_W (zero when unknown)
  int contributing_chunks = 0;
  int64_t observation_stamp_ns = 0;  // newest observation that contributed (or held)
};

class TemporalEnsembler {
 public:
  explicit TemporalEnsembler(EnsemblerOptions options);

  void add(ActionChunk chunk);
  // The ensembled target for absolute time t_ns. `measured_W` is the latest measured state
  // (used only when a hold starts); std::nullopt holds the last target instead.
  TickResult tick(int64_t t_ns, const std::optional<math::EeSample>& measured_W);

  std::size_t chunk_count() const { return chunks_.size(); }
  uint64_t degenerate_means() const { return degenerate_means_; }
  const EnsemblerOptions& options() const { return options_; }

 private:
  void drop_past(int64_t t_ns);
  bool ensemble(int64_t t_ns, TickResult& out);
  math::EeSample blend_pair(const math::EeSample& old_s, const math::EeSample& new_s);

  EnsemblerOptions options_;
  std::deque<ActionChunk> chunks_;  // oldest first
  std::optional<TickResult> last_;
  int64_t starved_since_ns_ = 0;
  bool starved_ = false;
  std::optional<math::EeSample> hold_W_;
  uint64_t degenerate_means_ = 0;
  // Scratch reused every tick (no allocation after warm-up).
  std::vector<const math::EeSample*> contributors_;
  std::vector<double> weights_;
  std::vector<Eigen::Isometry3d> poses_;
};

}  // namespace egomi::gateway
