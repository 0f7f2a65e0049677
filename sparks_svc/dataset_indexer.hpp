// The offline indexer of ./egomi sparks index (docs/sparks.md): adds the SPARKS keyframe
// column to every episode file of a converted LeRobot v2.1 dataset (docs/convert.md).
//
// For each data/chunk-*/episode_*.parquet: the head views from observation.state (columns
// 20..28, rot6d in info.json's egomi.rot6d_layout), index_episode(), and the frame_index
// values of the keyframes as `observation.sparks_keyframes` (int64[K] per row, oldest first,
// -1 for an empty slot). Each file is rewritten atomically (temporary file, fsync, rename);
// an existing keyframe column is replaced, so indexing again with other parameters is fine.
// Then meta/info.json gets the feature and `egomi.sparks` (the parameters), and
// meta/episodes_stats.jsonl the column's statistics, both replaced atomically.
//
// Errors (a missing or malformed info.json, a file without observation.state, rows out of
// frame order, an I/O failure) stop the run with a message naming the file.
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "sparks_svc/sparks_params.hpp"

namespace egomi::sparks {

struct IndexReport {
  int episodes = 0;
  int64_t frames = 0;
  uint64_t skipped_non_finite = 0;  // rows whose head pose was not usable
  double mean_keyframes = 0.0;      // average filled slots per row
  std::string error;                // empty on success
};

IndexReport index_dataset(const std::string& dataset_dir, const SparksParams& params);

}  // namespace egomi::sparks
