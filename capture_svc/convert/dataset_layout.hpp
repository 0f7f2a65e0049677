// The LeRobot v2.1 dataset layout this pipeline writes (PROTOCOLS.md §5, docs/convert.md):
// file paths, chunking, the feature list of meta/info.json and the parquet schema, and the
// names of the 29 state/action dimensions. One place, so that the converter, the merge and
// the tests agree.
//
// Threading: pure functions.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "services/parquet/schema.hpp"

namespace egomi::convert {

inline constexpr const char* kCodebaseVersion = "v2.1";
inline constexpr int64_t kChunkSize = 1000;
inline constexpr const char* kDataPath = "data/chunk-{episode_chunk:03d}/episode_{episode_index:06d}.parquet";
inline constexpr const char* kVideoPath =
    "videos/chunk-{episode_chunk:03d}/{video_key}/episode_{episode_index:06d}.mp4";
inline constexpr const char* kStateKey = "observation.state";
inline constexpr const char* kActionKey = "action";

// "observation.images.<camera>"
std::string video_key(const std::string& camera);

// Relative paths of one episode's files.
std::string data_file(int64_t episode_index);
std::string video_file(const std::string& key, int64_t episode_index);

// left_r6_0 .. left_r6_5, left_x, left_y, left_z, left_grip, right_..., head_r6_0 .., head_z.
std::vector<std::string> ee_dimension_names();

// Columns of a published episode file, in LeRobot's order: observation.state, action,
// timestamp, frame_index, episode_index, index, task_index, then observation.sparks_keyframes
// (int64[keyframes_K]).
std::vector<parquet::ColumnSpec> published_schema(int keyframes_K);
// The columns the converter stages before indices are known: state, action, timestamp,
// frame_index and the keyframes.
std::vector<parquet::ColumnSpec> staged_schema(int keyframes_K);

// The `huggingface` key/value metadata of a published file (HF datasets' feature types,
// so that fixed-length vectors load as Sequence(float32, length=29)).
std::string huggingface_metadata(int keyframes_K);

struct VideoFeature {
  std::string key;           // observation.images.<camera>
  int width_px = 0, height_px = 0;
  std::string codec, pix_fmt;
};

// The `features` object of info.json.
nlohmann::json info_features(int fps, const std::vector<VideoFeature>& videos, int keyframes_K);

}  // namespace egomi::convert
