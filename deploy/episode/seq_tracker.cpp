// SeqTracker: see seq_tracker.hpp.
#include "deploy/episode/seq_tracker.hpp"

namespace egomi::episode {

uint64_t SeqTracker::observe(uint32_t seq) {
  uint64_t gap = 0;
  if (last_ && seq == *last_) return 0;
  ++received_;
  if (last_ && seq > *last_) {
    gap = seq - *last_ - 1;
  } else if (last_) {
    ++restarts_;
  }
  missing_ += gap;
  last_ = seq;
  return gap;
}

}  // namespace egomi::episode
