// Range: an optional constraint on a numeric config value, checked as the value is read.
// Bounds are inclusive unless marked open; an omitted bound is unbounded. Either aggregate
// form `Range{0.0, 1.0}` (closed [0, 1]) or the named constructors below. The check applies
// to values found in the file (and to every element of a list or array), not to the
// caller's defaults. NaN never lies in a range.
#pragma once

#include <limits>
#include <string>

namespace egomi::config {

struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;
  bool max_open = false;

  static Range positive() { return Range{0.0, kInf, true, false}; }     // > 0
  static Range non_negative() { return Range{0.0, kInf}; }              // >= 0
  static Range at_least(double lo) { return Range{lo, kInf}; }          // >= lo
  static Range at_most(double hi) { return Range{-kInf, hi}; }          // <= hi
  static Range between(double lo, double hi) { return Range{lo, hi}; }  // [lo, hi]

  bool contains(double value) const;
  // "> 0", ">= 0.5", "<= 3", "in [0, 1]", "in (0, 1]"; empty when unbounded.
  std::string describe() const;

  static constexpr double kInf = std::numeric_limits<double>::infinity();
};

}  // namespace egomi::config
