// Feature statistics for episodes_stats.jsonl.
#include "capture_svc/convert/feature_stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace egomi::convert {
using nlohmann::json;

namespace {

template <typename T>
json stats_of(std::span<const T> values, int dim) {
  const std::size_t d = static_cast<std::size_t>(dim);
  const std::size_t n = d == 0 ? 0 : values.size() / d;
  std::vector<double> mn(d, std::numeric_limits<double>::infinity()), mx(d, -std::numeric_limits<double>::infinity()),
      sum(d, 0.0), sum_sq(d, 0.0);
  for (std::size_t r = 0; r < n; ++r) {
    for (std::size_t k = 0; k < d; ++k) {
      const auto v = static_cast<double>(values[r * d + k]);
      mn[k] = std::min(mn[k], v);
      mx[k] = std::max(mx[k], v);
      sum[k] += v;
    }
  }
  std::vector<double> mean(d), stdev(d);
  for (std::size_t k = 0; k < d; ++k) mean[k] = n ? sum[k] / static_cast<double>(n) : 0.0;
  for (std::size_t r = 0; r < n; ++r) {
    for (std::size_t k = 0; k < d; ++k) {
      const double e = static_cast<double>(values[r * d + k]) - mean[k];
      sum_sq[k] += e * e;
    }
  }
  for (std::size_t k = 0; k < d; ++k) stdev[k] = n ? std::sqrt(sum_sq[k] / static_cast<double>(n)) : 0.0;
  if (n == 0) std::fill(mn.begin(), mn.end(), 0.0), std::fill(mx.begin(), mx.end(), 0.0);
  return {{"min", mn}, {"max", mx}, {"mean", mean}, {"std", stdev}, {"count", {static_cast<int64_t>(n)}}};
}

}  // namespace

json vector_stats(std::span<const float> values, int dim) { return stats_of(values, dim); }
json vector_stats(std::span<const int64_t> values, int dim) { return stats_of(values, dim); }

json scalar_stats(std::span<const double> values) {
  double mn = 0.0, mx = 0.0, sum = 0.0, sq = 0.0;
  if (!values.empty()) {
    mn = *std::min_element(values.begin(), values.end());
    mx = *std::max_element(values.begin(), values.end());
  }
  for (double v : values) sum += v;
  const double n = static_cast<double>(values.size());
  const double mean = values.empty() ? 0.0 : sum / n;
  for (double v : values) sq += (v - mean) * (v - mean);
  const double stdev = values.empty() ? 0.0 : std::sqrt(sq / n);
  return {{"min", {mn}}, {"max", {mx}}, {"mean", {mean}}, {"std", {stdev}}, {"count", {static_cast<int64_t>(values.size())}}};
}

json image_stats(const lerobot_video::ImageStats& s) {
  auto chw = [](const std::array<double, 3>& v) { return json{{{v[0]}}, {{v[1]}}, {{v[2]}}}; };
  return {{"min", chw(s.min)}, {"max", chw(s.max)}, {"mean", chw(s.mean)}, {"std", chw(s.std)}, {"count", {s.count}}};
}

}  // namespace egomi::convert
