// Offline keyframe indices and the evaluation's baselines (index_episode.hpp).
#include "sparks_svc/index_episode.hpp"

#include <cmath>

#include "sparks_svc/keyframe_selector.hpp"

namespace egomi::sparks {

std::vector<int64_t> index_episode(std::span<const HeadView> views, const SparksParams& params,
                                   uint64_t* skipped_non_finite) {
  KeyframeSelector selector(params);
  const auto K = static_cast<std::size_t>(params.keyframes_K);
  std::vector<int64_t> out(views.size() * K, kEmptySlot);
  for (std::size_t i = 0; i < views.size(); ++i) {
    selector.step(views[i]);
    const auto memory = selector.keyframes();
    for (std::size_t k = 0; k < memory.size(); ++k) out[i * K + k] = memory[k].step;
  }
  if (skipped_non_finite != nullptr) *skipped_non_finite = selector.skipped_non_finite();
  return out;
}

std::vector<int64_t> index_episode_from_state(std::span<const float> state_rows, math::Rot6dLayout layout,
                                              const SparksParams& params, uint64_t* skipped_non_finite) {
  return index_episode(head_views_from_rows(state_rows, 29, layout), params, skipped_non_finite);
}

namespace {

// Fills row t from the ascending offsets (largest first gives oldest first), skipping < 0.
template <class Offset>
std::vector<int64_t> by_offsets(int64_t frames, int K, Offset offset) {
  std::vector<int64_t> out(static_cast<std::size_t>(frames * K), kEmptySlot);
  for (int64_t t = 0; t < frames; ++t) {
    std::size_t slot = static_cast<std::size_t>(t * K);
    for (int j = K; j >= 1; --j) {
      const int64_t tau = t - offset(j);
      if (tau >= 0) out[slot++] = tau;
    }
  }
  return out;
}

}  // namespace

std::vector<int64_t> index_fixed_window(int64_t frames, int keyframes_K) {
  return by_offsets(frames, keyframes_K, [](int j) { return static_cast<int64_t>(j); });
}

std::vector<int64_t> index_uniform_stride(int64_t frames, int keyframes_K, int lookback_L) {
  return by_offsets(frames, keyframes_K, [&](int j) {
    return std::max<int64_t>(1, std::llround(static_cast<double>(j) * lookback_L / keyframes_K));
  });
}

}  // namespace egomi::sparks
