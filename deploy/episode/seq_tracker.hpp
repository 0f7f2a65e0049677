// Counts samples lost between a publisher and us from the publisher's `seq` numbering. A seq
// that goes backwards is a restarted publisher (counted, not a loss); a repeated seq is a
// duplicate and ignored.
#pragma once

#include <cstdint>
#include <optional>

namespace egomi::episode {

class SeqTracker {
 public:
  // Returns the number of samples missing before this one.
  uint64_t observe(uint32_t seq);
  uint64_t received() const { return received_; }
  uint64_t missing() const { return missing_; }
  uint64_t restarts() const { return restarts_; }

 private:
  std::optional<uint32_t> last_;
  uint64_t received_ = 0;
  uint64_t missing_ = 0;
  uint64_t restarts_ = 0;
};

}  // namespace egomi::episode
