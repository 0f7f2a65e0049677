// PoseHistory: the last N head views from state/ee with their stamps, in a fixed ring, so a
// head frame can take the pose sample nearest its capture stamp. No allocation after
// construction.
//
// Threading: not synchronised; the service guards it with its mutex.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "sparks_svc/head_view.hpp"

namespace egomi::sparks {

class PoseHistory {
 public:
  explicit PoseHistory(std::size_t capacity = 64);
  void add(int64_t stamp_ns, const HeadView& view);
  // The view whose stamp is nearest `stamp_ns` if it is within max_skew_ns, else nullopt.
  std::optional<HeadView> nearest(int64_t stamp_ns, int64_t max_skew_ns) const;
  // True when a sample at or after stamp_ns is held (so nothing nearer can still arrive
  // from a source whose stamps increase).
  bool covers(int64_t stamp_ns) const { return count_ > 0 && newest_ns_ >= stamp_ns; }
  std::size_t size() const { return count_; }

 private:
  struct Sample {
    int64_t stamp_ns = 0;
    HeadView view;
  };
  std::vector<Sample> ring_;
  std::size_t next_ = 0;
  std::size_t count_ = 0;
  int64_t newest_ns_ = 0;
};

}  // namespace egomi::sparks
