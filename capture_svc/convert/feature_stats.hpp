// Per-episode feature statistics in the shape LeRobot v2.1's meta/episodes_stats.jsonl holds
// ({min, max, mean, std, count}; vectors per dimension, scalars as 1-element lists, images
// per RGB channel as (3, 1, 1) nested lists scaled to [0, 1]; std is the population one, as
// numpy's default).
//
// Threading: pure functions.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <nlohmann/json.hpp>

#include "capture_svc/lerobot_video/image_stats.hpp"

namespace egomi::convert {

// rows of `dim` floats each, row after row.
nlohmann::json vector_stats(std::span<const float> values, int dim);
nlohmann::json vector_stats(std::span<const int64_t> values, int dim);
nlohmann::json scalar_stats(std::span<const double> values);

nlohmann::json image_stats(const lerobot_video::ImageStats& s);

}  // namespace egomi::convert
