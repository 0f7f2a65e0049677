// Paths, schema and feature descriptions of the LeRobot v2.1 layout.
#include "capture_svc/convert/dataset_layout.hpp"

#include <cstdio>

#include "sparks_svc/sparks_params.hpp"

namespace egomi::convert {
namespace {
using nlohmann::json;
using parquet::ColumnSpec;
using parquet::ColumnType;

json scalar_feature(const char* dtype) { return {{"dtype", dtype}, {"shape", {1}}, {"names", nullptr}}; }
json hf_value(const char* dtype) { return {{"dtype", dtype}, {"_type", "Value"}}; }
}  // namespace

std::string video_key(const std::string& camera) { return "observation.images." + camera; }

std::string data_file(int64_t episode_index) {
  char buf[96];
  std::snprintf(buf, sizeof(buf), "data/chunk-%03lld/episode_%06lld.parquet",
                static_cast<long long>(episode_index / kChunkSize), static_cast<long long>(episode_index));
  return buf;
}

std::string video_file(const std::string& key, int64_t episode_index) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "chunk-%03lld/", static_cast<long long>(episode_index / kChunkSize));
  char name[48];
  std::snprintf(name, sizeof(name), "/episode_%06lld.mp4", static_cast<long long>(episode_index));
  return std::string("videos/") + buf + key + name;
}

std::vector<std::string> ee_dimension_names() {
  std::vector<std::string> n;
  for (const char* body : {"left", "right", "head"}) {
    for (int i = 0; i < 6; ++i) n.push_back(std::string(body) + "_r6_" + std::to_string(i));
    for (const char* a : {"_x", "_y", "_z"}) n.push_back(std::string(body) + a);
    if (std::string(body) != "head") n.push_back(std::string(body) + "_grip");
  }
  return n;
}

std::vector<ColumnSpec> staged_schema(int keyframes_K) {
  return {{kStateKey, ColumnType::kFloat32List, 29},
          {kActionKey, ColumnType::kFloat32List, 29},
          {"timestamp", ColumnType::kFloat32, 0},
          {"frame_index", ColumnType::kInt64, 0},
          {sparks::kKeyframesKey, ColumnType::kInt64List, keyframes_K}};
}

std::vector<ColumnSpec> published_schema(int keyframes_K) {
  std::vector<ColumnSpec> s = staged_schema(keyframes_K);
  const ColumnSpec keyframes = s.back();
  s.pop_back();
  for (const char* c : {"episode_index", "index", "task_index"}) s.push_back({c, ColumnType::kInt64, 0});
  s.push_back(keyframes);
  return s;
}

std::string huggingface_metadata(int keyframes_K) {
  const json seq = {{"feature", hf_value("float32")}, {"length", 29}, {"_type", "Sequence"}};
  const json features = {{kStateKey, seq},
                         {kActionKey, seq},
                         {"timestamp", hf_value("float32")},
                         {"frame_index", hf_value("int64")},
                         {"episode_index", hf_value("int64")},
                         {"index", hf_value("int64")},
                         {"task_index", hf_value("int64")},
                         {sparks::kKeyframesKey, {{"feature", hf_value("int64")}, {"length", keyframes_K}, {"_type", "Sequence"}}}};
  return json{{"info", {{"features", features}}}}.dump();
}

json info_features(int fps, const std::vector<VideoFeature>& videos, int keyframes_K) {
  const json names = ee_dimension_names();
  json f = json::object();
  f[kStateKey] = {{"dtype", "float32"}, {"shape", {29}}, {"names", names}};
  f[kActionKey] = {{"dtype", "float32"}, {"shape", {29}}, {"names", names}};
  for (const VideoFeature& v : videos) {
    f[v.key] = {{"dtype", "video"},
                {"shape", {v.height_px, v.width_px, 3}},
                {"names", {"height", "width", "channels"}},
                {"info",
                 {{"video.height", v.height_px},
                  {"video.width", v.width_px},
                  {"video.codec", v.codec},
                  {"video.pix_fmt", v.pix_fmt},
                  {"video.is_depth_map", false},
                  {"video.fps", fps},
                  {"video.channels", 3},
                  {"has_audio", false}}}};
  }
  f["timestamp"] = scalar_feature("float32");
  f["frame_index"] = scalar_feature("int64");
  f["episode_index"] = scalar_feature("int64");
  f["index"] = scalar_feature("int64");
  f["task_index"] = scalar_feature("int64");
  f[sparks::kKeyframesKey] = {{"dtype", "int64"}, {"shape", {keyframes_K}}, {"names", nullptr}};
  return f;
}

}  // namespace egomi::convert
