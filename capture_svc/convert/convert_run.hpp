// One `./egomi convert` run: discover the raw episodes, keep this shard's share, convert
// them on --jobs worker threads (skipping those a previous run finished with the same
// settings), publish the dataset and write the conversion report.
//
// Threading: run_conversion blocks; it owns its worker threads.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "capture_svc/convert/convert_settings.hpp"
#include "capture_svc/convert/dataset_publish.hpp"
#include "capture_svc/convert/episode_converter.hpp"

namespace egomi::convert {

struct Shard {
  int index = 0;   // 0 .. count-1
  int count = 1;
};

// "i/N" with 0 <= i < N; nullopt otherwise.
std::optional<Shard> parse_shard(const std::string& text);
// Episodes of `sorted` (discovery order) in shard s: position mod count == index.
std::vector<std::string> shard_share(const std::vector<std::string>& sorted, Shard s);

struct RunOptions {
  std::string raw_dir;
  std::string dataset;
  int jobs = 1;
  Shard shard;
  ConvertSettings settings;
  std::FILE* progress_out = stderr;
  bool interactive = false;    // redraw a progress bar
};

struct RunResult {
  bool ok = false;             // every episode converted or rejected, and published
  std::string error;           // set up or publish problem
  std::vector<EpisodeOutcome> outcomes;  // in discovery order
  PublishResult published;
  double wall_s = 0.0;
  nlohmann::json report;       // what conversion_report.json holds
};

RunResult run_conversion(const RunOptions& options);

}  // namespace egomi::convert
