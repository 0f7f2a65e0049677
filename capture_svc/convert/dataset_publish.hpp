// Publishing: turns staged episodes (episode_converter.hpp) into the LeRobot v2.1 dataset
// proper: episode indices in the order of the raw episodes' names, global frame indices,
// task indices in order of first appearance, data/ parquet files with every index column,
// videos/ hard-linked from the staging area, and meta/ (info.json, episodes.jsonl,
// tasks.jsonl, episodes_stats.jsonl). The same function publishes a single run, a shard
// and a merge of shards, so a merged dataset is identical to one converted in one run.
//
// The new data/, videos/ and meta/ are built under `.egomi/publish.tmp/` and swapped in
// folder by folder; a run killed while publishing leaves the staged episodes intact and the
// next run publishes again.
//
// Threading: one publish per dataset at a time.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "capture_svc/convert/convert_settings.hpp"

namespace egomi::convert {

struct PublishResult {
  bool ok = false;
  std::string error;
  int64_t episodes = 0;
  int64_t frames = 0;
  int64_t tasks = 0;
};

// staged_dirs: folders holding episode.json, frames.parquet and videos/ (any order).
// The settings written into info.json are those the episodes were staged with; they must
// all agree (a merge of shards converted differently is an error naming both).
PublishResult publish_dataset(const std::string& dataset, const std::vector<std::string>& staged_dirs);

// The staged episodes of a dataset (complete ones only, sorted).
std::vector<std::string> list_staged(const std::string& dataset);

}  // namespace egomi::convert
