// Why an episode is not in the dataset: a reason code (a stable snake_case name that
// scripts can count), a sentence for people, and the numbers behind it.
// The codes are listed in docs/convert.md.
//
// Threading: plain data.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace egomi::convert {

struct Reason {
  std::string code;        // e.g. "frame_gap"
  std::string message;     // e.g. "head: 0.0667 s between frames 41 and 42 (limit 0.05 s)"
  double value = 0.0;      // the measured number (NaN when none applies)
  double limit = 0.0;      // the threshold it broke (NaN when none applies)
  std::string unit;        // of value and limit
  std::string where;       // camera or stream name, empty for the whole episode
  double at_s = 0.0;       // seconds from the episode's first sample (NaN when not local)
};

using Reasons = std::vector<Reason>;

nlohmann::json to_json(const Reason& r);
Reason reason_from_json(const nlohmann::json& j);

}  // namespace egomi::convert
