// Userspace evaluation of CanFilter lists (can_bus.hpp), for transports without kernel
// filters (the userspace bus) and for tests. Pure: no I/O.
#pragma once

#include <span>

#include "services/can/can_bus.hpp"

namespace egomi::can {

// True when the frame passes one filter: same extended flag and
// (frame.id & mask) == (filter.id & mask) on the 11- or 29-bit id.
bool filter_matches(const CanFilter& filter, const CanFrame& frame);

// True when filters is empty, the frame is an error frame, or any filter matches.
bool passes_filters(std::span<const CanFilter> filters, const CanFrame& frame);

}  // namespace egomi::can
