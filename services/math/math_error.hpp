// MathError: the one exception type of egomi::math, thrown for bad runtime input (NaN
// poses, degenerate rot6d vectors, ill-defined means or alignments). Callers in a control
// loop catch it at the loop boundary (or use the try_* variants) and count it by reason.
#pragma once

#include <stdexcept>
#include <string>

namespace egomi::math {

/// Bad input to a math routine. what() names the routine and the offending value.
class MathError : public std::invalid_argument {
 public:
  explicit MathError(const std::string& message) : std::invalid_argument(message) {}
};

}  // namespace egomi::math
