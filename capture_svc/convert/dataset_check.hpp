// `./egomi dataset check DATASET`: reads a published dataset back independently of how it
// was written: meta/info.json and episodes.jsonl parse, every episode's parquet file reads
// (services/parquet reader) with the declared length, timestamps on the exact grid, indices
// consistent, and every video decodes with exactly one frame per row at pts = i/fps
// (libavformat, lerobot_video::check_dataset_video).
//
// Threading: a pure function over the file system.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace egomi::convert {

struct DatasetCheck {
  int64_t episodes = 0;
  int64_t videos = 0;
  std::vector<std::string> problems;
};

DatasetCheck check_dataset(const std::string& dataset);

}  // namespace egomi::convert
