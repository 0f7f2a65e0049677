// The state/ee ring of the service (pose_history.hpp).
#include "sparks_svc/pose_history.hpp"

#include <algorithm>

namespace egomi::sparks {

PoseHistory::PoseHistory(std::size_t capacity) : ring_(std::max<std::size_t>(capacity, 1)) {}

void PoseHistory::add(int64_t stamp_ns, const HeadView& view) {
  ring_[next_] = Sample{stamp_ns, view};
  next_ = (next_ + 1) % ring_.size();
  count_ = std::min(count_ + 1, ring_.size());
  newest_ns_ = count_ == 1 ? stamp_ns : std::max(newest_ns_, stamp_ns);
}

std::optional<HeadView> PoseHistory::nearest(int64_t stamp_ns, int64_t max_skew_ns) const {
  const Sample* best = nullptr;
  int64_t best_d = 0;
  for (std::size_t i = 0; i < count_; ++i) {
    const Sample& s = ring_[i];
    const int64_t d = s.stamp_ns > stamp_ns ? s.stamp_ns - stamp_ns : stamp_ns - s.stamp_ns;
    if (best == nullptr || d < best_d) {
      best = &s;
      best_d = d;
    }
  }
  if (best == nullptr || best_d > max_skew_ns) return std::nullopt;
  return best->view;
}

}  // namespace egomi::sparks
