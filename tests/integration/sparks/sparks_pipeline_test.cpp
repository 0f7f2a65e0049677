// The indexer on a real converted dataset, as a user runs it: ./egomi synth --task memory,
// ./egomi convert, ./egomi sparks index, then ./egomi dataset check (the dataset is still
// valid after the rewrite) and the column read back: one K-slot row per frame, causal, equal
// to index_episode_from_state() on the episode's own observation.state, and the side-table
// look of the memory task remembered after the head turned back.
#include <gtest/gtest.h>

#include <stdlib.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "services/parquet/reader.hpp"
#include "sparks_svc/dataset_indexer.hpp"
#include "sparks_svc/index_episode.hpp"
#include "tests/support/process.hpp"

namespace egomi::sparks {
namespace {
namespace fs = std::filesystem;
using testing::Process;
using testing::project_binary;

int run(const std::string& exe, const std::vector<std::string>& args, double timeout_s, std::string* out) {
  Process p(project_binary(exe), args);
  const auto rc = p.wait_exit(timeout_s);
  *out = p.stdout_text() + p.stderr_text();
  return rc.value_or(-1);
}

TEST(SparksPipelineTest, IndexesADatasetFromSynthAndConvertThatStillPassesTheCheck) {
  char t[] = "/tmp/egomi-sparks-pipeline-XXXXXX";
  ASSERT_NE(mkdtemp(t), nullptr);
  const fs::path root = t, raw = root / "raw", ds = root / "dataset";
  std::string out;
  ASSERT_EQ(run("egomi_synth", {"--task", "memory", "--seed", "4", "--episodes", "2", "--output", raw.string(),
                                "--speed", "20", "--width", "160", "--height", "120"}, 300.0, &out), 0) << out;
  ASSERT_EQ(run("egomi_convert", {raw.string(), ds.string(), "--codec", "h264", "--jobs", "2", "--progress", "lines"},
                300.0, &out), 0) << out;
  ASSERT_EQ(run("egomi_sparks_index", {ds.string()}, 120.0, &out), 0) << out;
  ASSERT_EQ(run("egomi_dataset", {"check", ds.string()}, 300.0, &out), 0) << out;

  const nlohmann::json info = nlohmann::json::parse(std::ifstream(ds / "meta/info.json"));
  EXPECT_EQ(info["features"][kKeyframesKey]["shape"][0], 4);
  const SparksParams params;
  const math::Rot6dLayout layout = math::parse_rot6d_layout(info["egomi"]["rot6d_layout"].get<std::string>());
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(ds / "data")) {
    if (e.path().extension() != ".parquet") continue;
    ++files;
    std::string error;
    const auto f = parquet::read_parquet_file(e.path().string(), &error);
    ASSERT_TRUE(f) << error;
    const int col = f->find(kKeyframesKey);
    ASSERT_GE(col, 0) << e.path();
    const auto& kf = f->columns[static_cast<std::size_t>(col)].ints;
    ASSERT_EQ(static_cast<int64_t>(kf.size()), f->num_rows * 4);
    const auto& state = f->columns[static_cast<std::size_t>(f->find("observation.state"))].floats;
    EXPECT_EQ(kf, index_episode_from_state(state, layout, params)) << e.path();
    int64_t filled = 0;
    for (int64_t i = 0; i < f->num_rows; ++i) {
      for (int k = 0; k < 4; ++k) {
        const int64_t tau = kf[static_cast<std::size_t>(i * 4 + k)];
        if (tau < 0) continue;
        ++filled;
        EXPECT_LT(tau, i) << "row " << i << ": keyframes are past frames";
      }
    }
    // The head turns left by ~95 deg and back: at the end the memory holds that look.
    const int64_t last = f->num_rows - 1;
    bool left_look = false;
    for (int k = 0; k < 4; ++k) {
      const int64_t tau = kf[static_cast<std::size_t>(last * 4 + k)];
      if (tau < 0) continue;
      const float* r6 = state.data() + tau * 29 + 20;  // x column of R_WH (columns layout)
      left_look = left_look || (layout == math::Rot6dLayout::kColumns && r6[1] > 0.5f);
    }
    EXPECT_TRUE(left_look) << e.path() << ": the side-table look is not in the last row's memory";
    EXPECT_GT(filled, f->num_rows);
  }
  EXPECT_EQ(files, 2);
  fs::remove_all(root);
}

}  // namespace
}  // namespace egomi::sparks
