// The conversion report: `<dataset>/conversion_report.json` (every episode's outcome, the
// rejected ones with their reason codes and numbers, totals and throughput) and
// `<dataset>/conversion_report.html` (the same, with per-episode SVG plots of the hand and
// head trajectories in the base frame: a top view and height over time).
//
// Threading: pure functions plus the two file writes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "capture_svc/convert/dataset_publish.hpp"
#include "capture_svc/convert/episode_converter.hpp"

namespace egomi::convert {

struct ReportInput {
  std::string raw_dir;
  std::string dataset;
  int shard_index = 0;
  int shard_count = 1;
  std::size_t discovered = 0;
  std::string settings_fingerprint;
  double wall_s = 0.0;
};

nlohmann::json build_report(const ReportInput& in, const std::vector<EpisodeOutcome>& outcomes,
                            const PublishResult& published);

// The report of a merged dataset: the shards' episodes, rejections and failures together,
// totals summed, the dataset's numbers from the merge's publish.
nlohmann::json merge_reports(const std::vector<nlohmann::json>& shard_reports, const std::string& dataset,
                             const PublishResult& published);

// Writes both files (the HTML reads each converted episode's staged trajectory).
std::string write_report(const std::string& dataset, const nlohmann::json& report);

// The HTML page of a report (exposed for tests).
std::string report_html(const nlohmann::json& report, const std::string& dataset);

}  // namespace egomi::convert
