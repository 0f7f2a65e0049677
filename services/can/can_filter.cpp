// Userspace CanFilter evaluation (can_filter.hpp).
#include "services/can/can_filter.hpp"

namespace egomi::can {

bool filter_matches(const CanFilter& filter, const CanFrame& frame) {
  if (filter.extended != frame.extended) {
    return false;
  }
  const uint32_t id_mask = frame.extended ? kExtendedIdMask : kStandardIdMask;
  const uint32_t mask = filter.mask & id_mask;
  return (frame.id & mask) == (filter.id & mask);
}

bool passes_filters(std::span<const CanFilter> filters, const CanFrame& frame) {
  if (filters.empty() || frame.error) {
    return true;
  }
  for (const CanFilter& filter : filters) {
    if (filter_matches(filter, frame)) {
      return true;
    }
  }
  return false;
}

}  // namespace egomi::can
