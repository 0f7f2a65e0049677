// ./egomi sparks index: the keyframe column of a converted dataset (dataset_indexer.hpp).
#include "sparks_svc/dataset_indexer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "capture_svc/convert/feature_stats.hpp"
#include "capture_svc/convert/file_util.hpp"
#include "services/parquet/reader.hpp"
#include "services/parquet/writer.hpp"
#include "sparks_svc/head_view.hpp"
#include "sparks_svc/index_episode.hpp"

namespace egomi::sparks {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The huggingface key/value metadata with the keyframe column declared as Sequence(int64, K).
std::string with_hf_feature(const std::string& text, int K) {
  json hf;
  try {
    hf = json::parse(text);
  } catch (const std::exception&) {
    return text;  // not ours to repair
  }
  hf["info"]["features"][kKeyframesKey] = {
      {"feature", {{"dtype", "int64"}, {"_type", "Value"}}}, {"length", K}, {"_type", "Sequence"}};
  return hf.dump();
}

struct EpisodeResult {
  int64_t episode_index = -1;
  std::vector<int64_t> keyframes;
};

std::string index_file(const std::string& path, const SparksParams& params, math::Rot6dLayout layout,
                       const parquet::ColumnSpec& column, IndexReport& report, EpisodeResult& result) {
  std::string error;
  std::optional<parquet::ParquetFile> file = parquet::read_parquet_file(path, &error);
  if (!file) return error;
  const int state = file->find("observation.state");
  const int frame = file->find("frame_index");
  if (state < 0 || frame < 0) return "'" + path + "' has no observation.state or frame_index column";
  const parquet::ColumnData& s = file->columns[static_cast<std::size_t>(state)];
  const parquet::ColumnData& f = file->columns[static_cast<std::size_t>(frame)];
  if (s.spec.type != parquet::ColumnType::kFloat32List || (file->num_rows > 0 && s.spec.list_size != 29)) {
    return "'" + path + "': observation.state is not float32[29]";
  }
  for (int64_t i = 0; i < file->num_rows; ++i) {
    if (f.ints[static_cast<std::size_t>(i)] != i) {
      return "'" + path + "': row " + std::to_string(i) + " has frame_index " +
             std::to_string(f.ints[static_cast<std::size_t>(i)]) + " (rows must be in frame order from 0)";
    }
  }
  if (const int e = file->find("episode_index"); e >= 0 && file->num_rows > 0) {
    result.episode_index = file->columns[static_cast<std::size_t>(e)].ints[0];
  }
  uint64_t skipped = 0;
  result.keyframes = index_episode_from_state(s.floats, layout, params, &skipped);  // steps = frame_index
  report.skipped_non_finite += skipped;
  report.frames += file->num_rows;
  for (int64_t v : result.keyframes) report.mean_keyframes += v >= 0 ? 1.0 : 0.0;

  std::vector<parquet::ColumnSpec> schema;
  std::vector<parquet::ColumnValues> values;
  for (const parquet::ColumnData& c : file->columns) {
    if (c.spec.name == kKeyframesKey) continue;  // indexed again: replaced
    parquet::ColumnSpec spec = c.spec;
    const bool list = spec.type == parquet::ColumnType::kFloat32List || spec.type == parquet::ColumnType::kInt64List;
    if (list && spec.list_size == 0) spec.list_size = 1;  // a file without rows reports 0
    schema.push_back(spec);
    if (c.spec.type == parquet::ColumnType::kFloat32 || c.spec.type == parquet::ColumnType::kFloat32List) {
      values.emplace_back(std::span<const float>(c.floats));
    } else {
      values.emplace_back(std::span<const int64_t>(c.ints));
    }
  }
  schema.push_back(column);
  values.emplace_back(std::span<const int64_t>(result.keyframes));

  parquet::WriterOptions options;
  options.compression = file->compression;
  options.fsync_on_close = true;
  for (const auto& [key, value] : file->key_value_metadata) {
    options.key_value_metadata.emplace_back(key, key == "huggingface" ? with_hf_feature(value, params.keyframes_K) : value);
  }
  const std::string tmp = path + ".sparks.tmp";
  auto writer = parquet::Writer::open(tmp, schema, options, &error);
  if (!writer) return error;
  if (!writer->append_columns(file->num_rows, values) || !writer->close()) {
    error = writer->error();
    writer.reset();
    ::unlink(tmp.c_str());
    return "'" + path + "': " + error;
  }
  return convert::rename_synced(tmp, path);
}

}  // namespace


IndexReport index_dataset(const std::string& dataset_dir, const SparksParams& params) {
  IndexReport report;
  if (const std::string e = validate(params); !e.empty()) {
    report.error = e;
    return report;
  }
  const parquet::ColumnSpec column{kKeyframesKey, parquet::ColumnType::kInt64List, params.keyframes_K};
  const std::string info_path = (fs::path(dataset_dir) / "meta" / "info.json").string();
  std::optional<json> info = convert::read_json_file(info_path);
  if (!info) {
    report.error = "cannot read '" + info_path + "' as JSON";
    return report;
  }
  math::Rot6dLayout layout;
  try {
    layout = math::parse_rot6d_layout(info->at("egomi").at("rot6d_layout").get<std::string>());
  } catch (const std::exception& e) {
    report.error = "'" + info_path + "': no usable egomi.rot6d_layout (" + e.what() + ")";
    return report;
  }
  std::vector<std::string> files;
  std::error_code ec;
  const fs::path data = fs::path(dataset_dir) / "data";
  if (fs::is_directory(data, ec)) {
    for (const auto& entry : fs::recursive_directory_iterator(data, ec)) {
      const std::string name = entry.path().filename().string();
      if (entry.is_regular_file() && name.rfind("episode_", 0) == 0 && entry.path().extension() == ".parquet") {
        files.push_back(entry.path().string());
      }
    }
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    report.error = "'" + dataset_dir + "' has no data/chunk-*/episode_*.parquet";
    return report;
  }
  std::vector<EpisodeResult> results;
  for (const std::string& path : files) {
    EpisodeResult r;
    const std::string e = index_file(path, params, layout, column, report, r);
    if (!e.empty()) {
      report.error = e;
      return report;
    }
    ++report.episodes;
    results.push_back(std::move(r));
  }
  if (report.frames > 0) report.mean_keyframes /= static_cast<double>(report.frames);

  (*info)["features"][kKeyframesKey] = sparks_feature(params);
  (*info)["egomi"]["sparks"] = sparks_info(params);
  if (const std::string e = convert::write_file_atomic(info_path, info->dump(4) + "\n"); !e.empty()) {
    report.error = e;
    return report;
  }
  const std::string stats_path = (fs::path(dataset_dir) / "meta" / "episodes_stats.jsonl").string();
  if (fs::exists(stats_path, ec)) {
    std::ifstream in(stats_path);
    std::ostringstream out;
    std::string line;
    int line_no = 0;
    while (std::getline(in, line)) {
      ++line_no;
      if (line.empty()) continue;
      json j;
      try {
        j = json::parse(line);
      } catch (const std::exception& e) {
        report.error = "'" + stats_path + "' line " + std::to_string(line_no) + ": " + e.what();
        return report;
      }
      const int64_t ep = j.value("episode_index", int64_t{-1});
      for (const EpisodeResult& r : results) {
        if (r.episode_index == ep) j["stats"][kKeyframesKey] = convert::vector_stats(std::span<const int64_t>(r.keyframes), params.keyframes_K);
      }
      out << j.dump() << "\n";
    }
    if (const std::string e = convert::write_file_atomic(stats_path, out.str()); !e.empty()) report.error = e;
  }
  return report;
}

}  // namespace egomi::sparks
