// Implementation of BenchReport: table, machine facts, JSON.
#include "tests/bench/bench_report.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>

namespace egomi::bench {

namespace {

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(colon + 2);
    }
  }
  return "unknown";
}

}  // namespace

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size())));
  return values[std::clamp<std::size_t>(rank, 1, values.size()) - 1];
}

void BenchReport::print_table() const {
  std::printf("\n%s\n", name_.c_str());
  std::printf("%-26s %-18s %12s %-8s %-24s %8s  %-22s %s\n", "case", "metric", "value", "unit",
              "baseline", "ratio", "target", "met");
  for (const auto& r : rows_) {
    const std::string ratio = r.ratio ? std::to_string(*r.ratio).substr(0, 7) : "-";
    const std::string met = r.met ? (*r.met ? "yes" : "NO") : "-";
    std::printf("%-26s %-18s %12.4f %-8s %-24s %8s  %-22s %s\n", r.case_name.c_str(),
                r.metric.c_str(), r.value, r.unit.c_str(),
                r.baseline_case.empty() ? "-" : r.baseline_case.c_str(), ratio.c_str(),
                r.target.empty() ? "-" : r.target.c_str(), met.c_str());
  }
  std::fflush(stdout);
}

void BenchReport::write_json(const std::string& path) const {
  nlohmann::json j;
  j["name"] = name_;
  j["machine"] = {{"cpus", std::thread::hardware_concurrency()}, {"model", cpu_model()}};
  j["rows"] = nlohmann::json::array();
  for (const auto& r : rows_) {
    nlohmann::json row = {{"case", r.case_name}, {"metric", r.metric}, {"value", r.value},
                          {"unit", r.unit}};
    row["baseline_case"] = r.baseline_case.empty() ? nlohmann::json() : nlohmann::json(r.baseline_case);
    row["baseline_value"] = r.baseline_case.empty() ? nlohmann::json() : nlohmann::json(r.baseline_value);
    row["ratio"] = r.ratio ? nlohmann::json(*r.ratio) : nlohmann::json();
    row["target"] = r.target.empty() ? nlohmann::json() : nlohmann::json(r.target);
    row["met"] = r.met ? nlohmann::json(*r.met) : nlohmann::json();
    j["rows"].push_back(row);
  }
  const std::filesystem::path p(path);
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << j.dump(2) << "\n";
}

}  // namespace egomi::bench
