// Range: membership test and the human-readable form used in error messages.
#include "services/config/range.hpp"

#include <charconv>
#include <cmath>

namespace egomi::config {
namespace {

std::string number_text(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

}  // namespace

bool Range::contains(double value) const {
  if (std::isnan(value)) {
    return false;
  }
  const bool above_min = min_open ? value > min : value >= min;
  const bool below_max = max_open ? value < max : value <= max;
  return above_min && below_max;
}

std::string Range::describe() const {
  const bool has_min = std::isfinite(min);
  const bool has_max = std::isfinite(max);
  if (has_min && has_max) {
    return std::string("in ") + (min_open ? "(" : "[") + number_text(min) + ", " +
           number_text(max) + (max_open ? ")" : "]");
  }
  if (has_min) {
    return (min_open ? "> " : ">= ") + number_text(min);
  }
  if (has_max) {
    return (max_open ? "< " : "<= ") + number_text(max);
  }
  return "";
}

}  // namespace egomi::config
