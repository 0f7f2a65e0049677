// Offline SPARKS: the per-frame keyframe indices of a whole episode, for training datasets
// (./egomi sparks index, and capture_svc/convert during conversion). No file I/O.
//
// Row i of the result holds the memory after step i of a KeyframeSelector fed the views in
// order (causal: row i depends on views 0..i only), so it is by construction what the online
// service publishes for the same stream. Layout: row-major, K values per row, the frame
// indices of the keyframes oldest first, then -1 for each empty slot.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "sparks_svc/head_view.hpp"
#include "sparks_svc/sparks_params.hpp"

namespace egomi::sparks {

inline constexpr int64_t kEmptySlot = -1;

// views.size() * params.keyframes_K values. Throws std::invalid_argument on bad params.
// `skipped_non_finite`, when given, receives the count of views that were skipped.
std::vector<int64_t> index_episode(std::span<const HeadView> views, const SparksParams& params,
                                   uint64_t* skipped_non_finite = nullptr);

// The same from an episode's observation.state rows (29 float32 per row, head pose at
// 20..28 in `layout`): what capture_svc/convert calls during conversion.
std::vector<int64_t> index_episode_from_state(std::span<const float> state_rows, math::Rot6dLayout layout,
                                              const SparksParams& params, uint64_t* skipped_non_finite = nullptr);

// The baselines of the evaluation, in the same layout (frame indices oldest first, -1
// padding). fixed window: the K frames before step t (t-K .. t-1); uniform stride: K frames
// spread over the window, t - round(j * L / K) for j = K .. 1. Frames before 0 are empty.
std::vector<int64_t> index_fixed_window(int64_t frames, int keyframes_K);
std::vector<int64_t> index_uniform_stride(int64_t frames, int keyframes_K, int lookback_L);

}  // namespace egomi::sparks
