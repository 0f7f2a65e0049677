// Implementation of ErrorCounters.
#include "services/core/error_counters.hpp"

namespace egomi {

ErrorCounters::Counter& ErrorCounters::counter(const std::string& reason) {
  std::lock_guard lock(mutex_);
  for (auto& [name, c] : counters_) {
    if (name == reason) return c;
  }
  counters_.emplace_back(std::piecewise_construct, std::forward_as_tuple(reason),
                         std::forward_as_tuple());
  return counters_.back().second;
}

std::vector<std::pair<std::string, uint64_t>> ErrorCounters::snapshot() const {
  std::lock_guard lock(mutex_);
  std::vector<std::pair<std::string, uint64_t>> out;
  out.reserve(counters_.size());
  for (const auto& [name, c] : counters_) out.emplace_back(name, c.value());
  return out;
}

}  // namespace egomi
