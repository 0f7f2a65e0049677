// ./egomi sparks index (egomi_sparks_index) on a dataset in ./egomi convert's layout
// (docs/convert.md: data/chunk-000/episode_*.parquet with observation.state float32[29] and
// the index columns, meta/info.json with egomi.rot6d_layout, meta/episodes_stats.jsonl): the
// keyframe column equals index_episode() on the file's head poses, every other column and
// the key/value metadata are kept, info.json and the stats gain the feature, indexing again
// replaces the column, and a folder that is not a dataset is an error naming the file.
#include <gtest/gtest.h>

#include <stdlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "services/math/ee_vector.hpp"
#include "services/parquet/reader.hpp"
#include "services/parquet/writer.hpp"
#include "sparks_svc/dataset_indexer.hpp"
#include "sparks_svc/head_view.hpp"
#include "sparks_svc/index_episode.hpp"
#include "tests/support/process.hpp"

namespace egomi::sparks {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kHf =
    R"({"info":{"features":{"observation.state":{"feature":{"dtype":"float32","_type":"Value"},"length":29,"_type":"Sequence"}}}})";

class Dataset {
 public:
  Dataset() {
    char t[] = "/tmp/egomi-sparks-index-XXXXXX";
    if (mkdtemp(t) == nullptr) throw std::runtime_error("mkdtemp failed");
    root_ = t;
    fs::create_directories(root_ + "/meta");
    fs::create_directories(root_ + "/data/chunk-000");
    json info = {{"codebase_version", "v2.1"}, {"fps", 30}, {"total_episodes", 2},
                 {"features", {{"observation.state", {{"dtype", "float32"}, {"shape", {29}}, {"names", nullptr}}}}},
                 {"egomi", {{"rot6d_layout", "columns"}}}};
    std::ofstream(root_ + "/meta/info.json") << info.dump(4);
    std::ofstream stats(root_ + "/meta/episodes_stats.jsonl");
    for (int ep = 0; ep < 2; ++ep) {
      write_episode(ep, ep == 0 ? 200 : 150);
      stats << json{{"episode_index", ep}, {"stats", json::object()}}.dump() << "\n";
    }
  }
  ~Dataset() { fs::remove_all(root_); }
  const std::string& root() const { return root_; }
  std::string file(int ep) const {
    char name[64];
    std::snprintf(name, sizeof name, "/data/chunk-000/episode_%06d.parquet", ep);
    return root_ + name;
  }

 private:
  void write_episode(int ep, int n) {
    std::vector<float> state;
    std::vector<float> ts;
    std::vector<int64_t> frame, episode, index, task;
    for (int i = 0; i < n; ++i) {
      math::EeSample s;
      const double yaw = 1.6 * std::sin(0.03 * i + ep);
      s.X_WH.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                         Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY())).toRotationMatrix();
      s.X_WH.translation() = Eigen::Vector3d(0.1, 0.0, 1.45);
      const math::EeVector v = math::pack_ee(s, math::Rot6dLayout::kColumns);
      for (int k = 0; k < 29; ++k) state.push_back(static_cast<float>(v[k]));
      if (i == 40) state[state.size() - 29 + 20] = std::nanf("");  // one NaN head pose
      ts.push_back(static_cast<float>(i / 30.0));
      frame.push_back(i);
      episode.push_back(ep);
      index.push_back(ep * 1000 + i);
      task.push_back(0);
    }
    std::vector<parquet::ColumnSpec> schema = {{"observation.state", parquet::ColumnType::kFloat32List, 29},
                                               {"timestamp", parquet::ColumnType::kFloat32, 0},
                                               {"frame_index", parquet::ColumnType::kInt64, 0},
                                               {"episode_index", parquet::ColumnType::kInt64, 0},
                                               {"index", parquet::ColumnType::kInt64, 0},
                                               {"task_index", parquet::ColumnType::kInt64, 0}};
    parquet::WriterOptions o;
    o.key_value_metadata = {{"huggingface", kHf}};
    std::string error;
    auto w = parquet::Writer::open(file(ep), schema, o, &error);
    ASSERT_TRUE(w) << error;
    const std::vector<parquet::ColumnValues> cols = {std::span<const float>(state), std::span<const float>(ts),
                                                     std::span<const int64_t>(frame), std::span<const int64_t>(episode),
                                                     std::span<const int64_t>(index), std::span<const int64_t>(task)};
    ASSERT_TRUE(w->append_columns(n, cols)) << w->error();
    ASSERT_TRUE(w->close()) << w->error();
  }
  std::string root_;
};

int run_index(const std::vector<std::string>& args, std::string* err) {
  testing::Process p(testing::project_binary("egomi_sparks_index"), args);
  const auto rc = p.wait_exit(60.0);
  *err = p.stderr_text() + p.stdout_text();
  return rc.value_or(-1);
}

TEST(SparksIndexTest, WritesTheOfflineKeyframesIntoEveryEpisodeAndTheMetadata) {
  const Dataset ds;
  std::string out;
  const int rc = run_index({ds.root(), "--lookback", "40", "--keyframes", "4"}, &out);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("2 episodes, 350 frames"), std::string::npos) << out;
  SparksParams p;
  p.lookback_L = 40;
  p.keyframes_K = 4;
  for (int ep = 0; ep < 2; ++ep) {
    std::string error;
    const auto f = parquet::read_parquet_file(ds.file(ep), &error);
    ASSERT_TRUE(f) << error;
    const int kf = f->find(kKeyframesKey);
    ASSERT_GE(kf, 0);
    const parquet::ColumnData& col = f->columns[static_cast<std::size_t>(kf)];
    EXPECT_EQ(col.spec.list_size, 4);
    const auto& state = f->columns[static_cast<std::size_t>(f->find("observation.state"))].floats;
    const std::vector<int64_t> expected = index_episode(head_views_from_rows(state, 29, math::Rot6dLayout::kColumns), p);
    EXPECT_EQ(col.ints, expected) << "episode " << ep;
    EXPECT_EQ(f->columns.size(), 7u);
    EXPECT_EQ(f->columns[static_cast<std::size_t>(f->find("index"))].ints[5], ep * 1000 + 5) << "other columns kept";
    ASSERT_EQ(f->key_value_metadata.size(), 1u);
    const json hf = json::parse(f->key_value_metadata[0].second);
    EXPECT_EQ(hf["info"]["features"][kKeyframesKey]["length"], 4);
    EXPECT_TRUE(hf["info"]["features"].contains("observation.state"));
  }
  const json info = json::parse(std::ifstream(ds.root() + "/meta/info.json"));
  EXPECT_EQ(info["features"][kKeyframesKey], (json{{"dtype", "int64"}, {"shape", {4}}, {"names", nullptr}}));
  EXPECT_EQ(info["egomi"]["sparks"]["lookback_L"], 40);
  EXPECT_EQ(info["egomi"]["rot6d_layout"], "columns");
  std::ifstream stats(ds.root() + "/meta/episodes_stats.jsonl");
  std::string line;
  int lines = 0;
  while (std::getline(stats, line)) {
    const json j = json::parse(line);
    EXPECT_EQ(j["stats"][kKeyframesKey]["count"][0], j["episode_index"] == 0 ? 200 : 150);
    ++lines;
  }
  EXPECT_EQ(lines, 2);

  // Again with K = 2: the column is replaced, not added.
  ASSERT_EQ(run_index({ds.root(), "--keyframes", "2"}, &out), 0) << out;
  std::string error;
  const auto f = parquet::read_parquet_file(ds.file(0), &error);
  ASSERT_TRUE(f) << error;
  EXPECT_EQ(f->columns.size(), 7u);
  EXPECT_EQ(f->columns[static_cast<std::size_t>(f->find(kKeyframesKey))].spec.list_size, 2);
  for (const auto& entry : fs::directory_iterator(ds.root() + "/data/chunk-000")) {
    EXPECT_EQ(entry.path().extension(), ".parquet") << "left behind: " << entry.path();
  }
}

TEST(SparksIndexTest, AFolderThatIsNotADatasetIsAnErrorNamingTheFile) {
  char t[] = "/tmp/egomi-sparks-index-XXXXXX";
  ASSERT_NE(mkdtemp(t), nullptr);
  std::string out;
  const int rc = run_index({t}, &out);
  EXPECT_NE(rc, 0);
  EXPECT_NE(out.find(std::string(t) + "/meta/info.json"), std::string::npos) << out;
  fs::remove_all(t);
  EXPECT_EQ(run_index({"--keyframes", "9", "/nonexistent"}, &out), 2) << out;
}

}  // namespace
}  // namespace egomi::sparks
