// The common report of every benchmark in tests/bench: a table on stdout and one JSON file
// of the shape {"name", "machine": {cpus, model}, "rows": [{case, metric, value, unit,
// baseline_case, baseline_value, ratio, target, met}]}. The baseline of a row is measured
// in the same run (machines are shared and noisy: ratios compare, absolute figures inform).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace egomi::bench {

struct BenchRow {
  std::string case_name;
  std::string metric;
  double value = 0.0;
  std::string unit;
  std::string baseline_case;       // empty when the row has no baseline
  double baseline_value = 0.0;
  std::optional<double> ratio;     // baseline_value / value, or as the target defines it
  std::string target;              // the goal restated, empty when informative only
  std::optional<bool> met;         // whether the target was met in this run

  // A measured value without baseline or target.
  static BenchRow measured(std::string case_name, std::string metric, double value,
                           std::string unit) {
    BenchRow r;
    r.case_name = std::move(case_name);
    r.metric = std::move(metric);
    r.value = value;
    r.unit = std::move(unit);
    return r;
  }
  // The same row compared with a baseline measured in the same run (ratio = baseline/value).
  BenchRow against(std::string baseline, double baseline_value_) const {
    BenchRow r = *this;
    r.baseline_case = std::move(baseline);
    r.baseline_value = baseline_value_;
    r.ratio = baseline_value_ / value;
    return r;
  }
  BenchRow with_target(std::string target_, bool met_) const {
    BenchRow r = *this;
    r.target = std::move(target_);
    r.met = met_;
    return r;
  }
};

class BenchReport {
 public:
  explicit BenchReport(std::string name) : name_(std::move(name)) {}
  void add(BenchRow row) { rows_.push_back(std::move(row)); }
  const std::vector<BenchRow>& rows() const { return rows_; }
  void print_table() const;
  // Writes the JSON file (creating its directory); throws std::runtime_error on failure.
  void write_json(const std::string& path) const;

 private:
  std::string name_;
  std::vector<BenchRow> rows_;
};

// Median and other order statistics of a sample (copied; the input is left as it was).
double percentile(std::vector<double> values, double q);

}  // namespace egomi::bench
