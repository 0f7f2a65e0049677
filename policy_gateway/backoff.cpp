// Capped exponential backoff: see backoff.hpp.
#include "policy_gateway/backoff.hpp"

#include <algorithm>
#include <cmath>

namespace egomi::gateway {

double Backoff::next_s() {
  const double d = initial_s_ * std::pow(2.0, std::min(attempts_, 30));
  ++attempts_;
  return std::min(d, max_s_);
}

}  // namespace egomi::gateway
