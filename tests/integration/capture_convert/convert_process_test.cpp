// ./egomi convert as a user runs it, on episodes from ./egomi synth (real processes, real
// files): every injected fault rejected with its reason code and the rest converted; the
// dataset read back by independent readers (DuckDB for every parquet file, libavformat for
// every video via egomi_dataset check) and compared with the source; a run killed with
// SIGKILL resumes without half-written episodes; shards merged equal one run; a resumed run
// with other settings is refused; a round trip through the openpi module on dataset rows.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "capture_svc/convert/dataset_layout.hpp"
#include "capture_svc/convert/episode_plan.hpp"
#include "capture_svc/convert/raw_episode.hpp"
#include "raw_episode_builder.hpp"
#include "services/parquet/reader.hpp"
#include "sparks_svc/index_episode.hpp"
#include "tests/support/dds_harness.hpp"
#include "tests/support/process.hpp"

namespace {

namespace fs = std::filesystem;
using egomi::testing::Process;
using egomi::testing::project_binary;
using egomi::testing::wait_until;
using nlohmann::json;

json read_json(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class Convert : public ::testing::Test {
 protected:
  static inline fs::path root_;
  static inline fs::path raw_;
  static inline fs::path dataset_;
  static inline std::map<std::string, std::string> expected_;  // raw episode name -> reason code ("" = converted)
  static inline std::string setup_error_;

  static std::vector<fs::path> synth(const std::vector<std::string>& args) {
    static int calls = 0;
    const fs::path out = root_ / ("synth_out_" + std::to_string(calls++));
    std::vector<std::string> a = args;
    a.insert(a.end(), {"--output", out.string(), "--speed", "20", "--width", "160", "--height", "120"});
    Process p(project_binary("egomi_synth"), a);
    if (p.wait_exit(180.0) != std::optional<int>(0)) {
      setup_error_ = "egomi_synth failed: " + p.stderr_text();
      return {};
    }
    std::vector<fs::path> made;
    for (const auto& e : fs::directory_iterator(out)) made.push_back(e.path());
    std::sort(made.begin(), made.end());
    return made;
  }

  // Moves a synth episode into raw_ under a chosen (sortable) name.
  static fs::path add(const fs::path& episode, const std::string& name, const std::string& expected_code) {
    const fs::path target = raw_ / name;
    fs::rename(episode, target);
    expected_[name] = expected_code;
    return target;
  }

  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("egomi-convert-test-" + std::to_string(getpid()));
    raw_ = root_ / "raw";
    dataset_ = root_ / "dataset";
    fs::remove_all(root_);
    fs::create_directories(raw_);
    auto one = [](std::vector<std::string> args) {
      const auto m = synth(args);
      return m.empty() ? fs::path() : m.front();
    };
    const fs::path clean = one({"--task", "tabletop_transfer", "--seed", "1"});
    if (clean.empty()) return;
    // Copies of the clean episode with a fault each (made before the clean one moves).
    auto copy = [&](const std::string& name, const std::string& code) {
      fs::copy(clean, raw_ / name, fs::copy_options::recursive);
      expected_[name] = code;
      return raw_ / name;
    };
    const fs::path truncated = copy("episode_20260101T000005Z_000005", "video_truncated");
    fs::resize_file(truncated / "cameras/wrist_right.mp4", fs::file_size(truncated / "cameras/wrist_right.mp4") / 2);
    const fs::path nan = copy("episode_20260101T000006Z_000006", "non_finite");
    {
      // Row 200 of vr.csv gets a NaN head x.
      std::ifstream in(nan / "streams/vr.csv");
      std::vector<std::string> lines;
      for (std::string l; std::getline(in, l);) lines.push_back(l);
      std::string& row = lines.at(200);
      const auto c1 = row.find(',', row.find(',', row.find(',', row.find(',') + 1) + 1) + 1);  // after head_tracked
      const auto c2 = row.find(',', c1 + 1);
      row = row.substr(0, c1 + 1) + "nan" + row.substr(c2);
      std::ofstream out(nan / "streams/vr.csv", std::ios::trunc);
      for (const auto& l : lines) out << l << "\n";
    }
    const fs::path fps = copy("episode_20260101T000007Z_000007", "fps_mismatch");
    {
      json m = read_json(fps / "meta.json");
      m["cameras"][0]["fps"] = 25.0;
      std::ofstream(fps / "meta.json", std::ios::trunc) << m.dump(1);
    }
    copy("episode_20260101T000008Z_000008.partial", "partial");
    add(clean, "episode_20260101T000001Z_000001", "");
    const fs::path memory = one({"--task", "memory", "--seed", "2"});
    const fs::path dropped = one({"--task", "memory", "--seed", "3", "--fault", "dropped_frames"});
    const fs::path glitch = one({"--task", "tabletop_transfer", "--seed", "4", "--fault", "tracking_glitch"});
    const fs::path cutoff = one({"--task", "tabletop_transfer", "--seed", "5", "--fault", "cutoff"});
    if (memory.empty() || dropped.empty() || glitch.empty() || cutoff.empty()) return;
    add(memory, "episode_20260101T000002Z_000002", "");
    add(dropped, "episode_20260101T000003Z_000003", "frame_gap");
    add(glitch, "episode_20260101T000004Z_000004", "tracking_lost");
    add(cutoff, "episode_20260101T000009Z_000009", "too_short");
    // The cut-off episode (60 % of 11.5 s) is shorter than the task needs.
    std::ofstream(root_ / "convert.yaml") << "convert:\n  validation:\n    min_length_s: 7.5\n";
    Process p(project_binary("egomi_convert"), {raw_.string(), dataset_.string(), "--jobs", "2", "--config",
                                               (root_ / "convert.yaml").string()});
    if (p.wait_exit(300.0) != std::optional<int>(0)) setup_error_ = "egomi_convert failed: " + p.stderr_text() + p.stdout_text();
  }

  static void TearDownTestSuite() { fs::remove_all(root_); }

  void SetUp() override { ASSERT_TRUE(setup_error_.empty()) << setup_error_; }

  static int run(const std::vector<std::string>& args, std::string* out = nullptr, const std::string& program = "egomi_convert") {
    Process p(project_binary(program), args);
    const auto rc = p.wait_exit(300.0);
    if (out) *out = p.stdout_text() + p.stderr_text();
    return rc.value_or(-1);
  }
};

TEST_F(Convert, EveryInjectedFaultIsRejectedWithItsReasonAndTheRestIsConverted) {
  const json report = read_json(dataset_ / "conversion_report.json");
  std::map<std::string, std::vector<std::string>> got;
  for (const json& e : report["rejected"]) {
    for (const json& r : e["reasons"]) {
      got[e["raw_episode"]].push_back(r["code"]);
      EXPECT_FALSE(r["message"].get<std::string>().empty());
    }
  }
  for (const auto& [name, code] : expected_) {
    if (code.empty()) {
      EXPECT_EQ(got.count(name), 0u) << name << " was rejected: " << (got.count(name) ? got[name][0] : "");
    } else {
      ASSERT_EQ(got.count(name), 1u) << name << " should be rejected with " << code;
      EXPECT_NE(std::find(got[name].begin(), got[name].end(), code), got[name].end()) << name << ": " << got[name][0];
    }
  }
  EXPECT_EQ(report["totals"]["converted"], 2);
  EXPECT_EQ(report["totals"]["rejected"], 7);
  const json info = read_json(dataset_ / "meta/info.json");
  EXPECT_EQ(info["codebase_version"], "v2.1");
  EXPECT_EQ(info["total_episodes"], 2);
  EXPECT_EQ(info["total_videos"], 6);
  EXPECT_EQ(info["egomi"]["rot6d_layout"], "columns");
  EXPECT_TRUE(fs::exists(dataset_ / "conversion_report.html"));
  EXPECT_NE(read_text(dataset_ / "conversion_report.html").find("<svg"), std::string::npos);
}

TEST_F(Convert, EveryVideoHasOneFramePerRowAtExactTimes) {
  std::string out;
  EXPECT_EQ(run({"check", dataset_.string()}, &out, "egomi_dataset"), 0) << out;
  EXPECT_NE(out.find("2 episodes, 6 videos checked, 0 problems"), std::string::npos) << out;
}

TEST_F(Convert, DuckDbReadsEveryParquetFileWithTheSourceValues) {
  const fs::path readers = fs::path(EGOMI_SOURCE_DIR) / "tests/readers";
  if (!fs::exists(readers / "node_modules/@duckdb/node-api")) {
    GTEST_SKIP() << "DuckDB reader not installed: run ./egomi setup (npm ci in tests/readers)";
  }
  std::vector<std::string> files;
  for (int i = 0; i < 2; ++i) files.push_back((dataset_ / egomi::convert::data_file(i)).string());
  std::vector<std::string> args = {(readers / "parquet_dump.mjs").string()};
  args.insert(args.end(), files.begin(), files.end());
  Process node("/usr/bin/node", args);
  ASSERT_EQ(node.wait_exit(120.0), std::optional<int>(0)) << node.stderr_text();
  const json dump = json::parse(node.stdout_text());
  ASSERT_EQ(dump["files"].size(), 2u);
  const std::vector<std::pair<std::string, std::string>> schema = {
      {"observation.state", "FLOAT[]"}, {"action", "FLOAT[]"}, {"timestamp", "FLOAT"}, {"frame_index", "BIGINT"},
      {"episode_index", "BIGINT"},      {"index", "BIGINT"},   {"task_index", "BIGINT"},
      {"observation.sparks_keyframes", "BIGINT[]"}};
  // The source: the raw episodes in name order (episode index order), planned again here.
  const std::vector<std::string> sources = {"episode_20260101T000001Z_000001", "episode_20260101T000002Z_000002"};
  int64_t global = 0;
  for (std::size_t f = 0; f < 2; ++f) {
    const json& file = dump["files"][f];
    ASSERT_EQ(file["columns"].size(), schema.size());
    for (std::size_t c = 0; c < schema.size(); ++c) {
      EXPECT_EQ(file["columns"][c]["name"], schema[c].first);
      EXPECT_EQ(file["columns"][c]["type"], schema[c].second) << schema[c].first;
    }
    const auto raw = egomi::convert::read_raw_episode((raw_ / sources[f]).string());
    ASSERT_TRUE(raw.episode) << raw.error;
    egomi::convert::ConvertSettings settings;
    settings.validation.min_length_s = 7.5;
    const auto plan = egomi::convert::plan_episode(*raw.episode, settings);
    ASSERT_TRUE(plan.plan);
    const json& rows = file["rows"];
    ASSERT_EQ(rows.size(), plan.plan->frames());
    // The keyframe column is SPARKS run offline over the episode's head poses.
    std::vector<float> state_rows;
    for (const auto& row : plan.plan->state) state_rows.insert(state_rows.end(), row.begin(), row.end());
    const std::vector<int64_t> keyframes =
        egomi::sparks::index_episode_from_state(state_rows, egomi::math::Rot6dLayout::kColumns, egomi::sparks::SparksParams{});
    for (std::size_t r = 0; r < rows.size(); ++r) {
      auto hex = [](const egomi::convert::Row29& v) {
        std::string s;
        char buf[9];
        for (float x : v) {
          uint32_t u;
          std::memcpy(&u, &x, 4);
          std::snprintf(buf, sizeof(buf), "%08x", u);
          s += buf;
        }
        return s;
      };
      ASSERT_EQ(rows[r][0], hex(plan.plan->state[r])) << "row " << r;
      ASSERT_EQ(rows[r][1], hex(plan.plan->action[r])) << "row " << r;
      const float ts = static_cast<float>(static_cast<double>(r) / 30.0);
      uint32_t u;
      std::memcpy(&u, &ts, 4);
      char buf[9];
      std::snprintf(buf, sizeof(buf), "%08x", u);
      ASSERT_EQ(rows[r][2], buf) << "row " << r;
      ASSERT_EQ(rows[r][3], std::to_string(r));
      ASSERT_EQ(rows[r][4], std::to_string(f));
      ASSERT_EQ(rows[r][5], std::to_string(global + static_cast<int64_t>(r)));
      ASSERT_EQ(rows[r][7].size(), 4u);
      for (std::size_t k = 0; k < 4; ++k) ASSERT_EQ(rows[r][7][k], std::to_string(keyframes[r * 4 + k])) << "row " << r;
    }
    global += static_cast<int64_t>(rows.size());
  }
  EXPECT_EQ(read_json(dataset_ / "meta/info.json")["total_frames"], global);
}

TEST_F(Convert, AKilledRunLeavesNoHalfEpisodeAndTheNextRunResumes) {
  const fs::path raw = root_ / "raw_resume", ds = root_ / "ds_resume";
  fs::create_directories(raw);
  for (int i = 0; i < 4; ++i) {
    fs::copy(raw_ / "episode_20260101T000001Z_000001", raw / ("episode_20260201T00000" + std::to_string(i) + "Z_00000" + std::to_string(i)),
             fs::copy_options::recursive);
  }
  {
    Process p(project_binary("egomi_convert"), {raw.string(), ds.string(), "--jobs", "1", "--no-remux", "--codec", "h264"});
    // Kill it once the first episode is staged, while the second is being encoded.
    ASSERT_TRUE(wait_until([&] { return fs::exists(ds / ".egomi/staged/episode_20260201T000000Z_000000/episode.json"); }, 120.0));
    ::kill(p.pid(), SIGKILL);
    p.wait_exit(10.0);
  }
  for (const auto& e : fs::recursive_directory_iterator(ds)) {
    const std::string rel = fs::relative(e.path(), ds).string();
    if (rel.starts_with(".egomi/staged/") && rel.find(".tmp") != std::string::npos) continue;  // staging scratch
    EXPECT_EQ(rel.find(".tmp"), std::string::npos) << rel;
  }
  std::string out;
  ASSERT_EQ(run({raw.string(), ds.string(), "--jobs", "2", "--no-remux", "--codec", "h264", "--progress", "lines"}, &out), 0) << out;
  EXPECT_NE(out.find("already converted"), std::string::npos) << out;
  const json report = read_json(ds / "conversion_report.json");
  EXPECT_GE(report["totals"]["resumed"].get<int>(), 1);
  EXPECT_GE(report["totals"]["converted"].get<int>(), 1) << "the kill came after the first run had finished";
  EXPECT_EQ(report["totals"]["dataset_episodes"], 4);
  EXPECT_EQ(run({"check", ds.string()}, &out, "egomi_dataset"), 0) << out;
  for (const auto& e : fs::recursive_directory_iterator(ds)) EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
}

TEST_F(Convert, ShardsMergedEqualOneRun) {
  const fs::path s0 = root_ / "shard0", s1 = root_ / "shard1", merged = root_ / "merged";
  const std::string cfg = (root_ / "convert.yaml").string();
  std::string out;
  ASSERT_EQ(run({raw_.string(), s0.string(), "--shard", "0/2", "--config", cfg}, &out), 0) << out;
  ASSERT_EQ(run({raw_.string(), s1.string(), "--shard", "1/2", "--config", cfg}, &out), 0) << out;
  const json r0 = read_json(s0 / "conversion_report.json"), r1 = read_json(s1 / "conversion_report.json");
  EXPECT_EQ(r0["totals"]["in_shard"].get<int>() + r1["totals"]["in_shard"].get<int>(), 9);
  EXPECT_EQ(r0["totals"]["dataset_episodes"], 1);
  EXPECT_EQ(r1["totals"]["dataset_episodes"], 1);
  ASSERT_EQ(run({"merge", merged.string(), s0.string(), s1.string()}, &out, "egomi_dataset"), 0) << out;
  for (const std::string f : {"meta/info.json", "meta/episodes.jsonl", "meta/tasks.jsonl", "meta/episodes_stats.jsonl"}) {
    EXPECT_EQ(read_text(merged / f), read_text(dataset_ / f)) << f;
  }
  for (int i = 0; i < 2; ++i) {
    const std::string f = egomi::convert::data_file(i);
    EXPECT_EQ(read_text(merged / f), read_text(dataset_ / f)) << f;
    for (const char* cam : {"head", "wrist_left", "wrist_right"}) {
      const std::string v = egomi::convert::video_file(egomi::convert::video_key(cam), i);
      EXPECT_EQ(read_text(merged / v), read_text(dataset_ / v)) << v;
    }
  }
  EXPECT_EQ(run({"check", merged.string()}, &out, "egomi_dataset"), 0) << out;
  const json report = read_json(merged / "conversion_report.json");
  EXPECT_EQ(report["totals"]["rejected"], 7);
  EXPECT_EQ(report["rejected"].size(), 7u);
  EXPECT_EQ(report["totals"]["dataset_episodes"], 2);
}

TEST_F(Convert, AnH264DatasetRemuxesCleanEpisodesAndEncodesTheOthers) {
  // With a gap limit that lets the dropped-frames episode through, it needs re-encoding while
  // the clean ones are copied; one H.264 dataset holds both.
  const fs::path ds = root_ / "h264", cfg = root_ / "lenient.yaml";
  std::ofstream(cfg) << "convert:\n  codec: h264\n  validation:\n    min_length_s: 7.5\n    max_frame_gap_periods: 4.5\n";
  std::string out;
  ASSERT_EQ(run({raw_.string(), ds.string(), "--config", cfg.string()}, &out), 0) << out;
  const json dropped = read_json(ds / ".egomi/staged/episode_20260101T000003Z_000003/episode.json");
  const json clean = read_json(ds / ".egomi/staged/episode_20260101T000001Z_000001/episode.json");
  for (const json& c : dropped["cameras"]) EXPECT_FALSE(c["remuxed"].get<bool>()) << c["name"];
  for (const json& c : clean["cameras"]) EXPECT_TRUE(c["remuxed"].get<bool>()) << c["name"];
  const json info = read_json(ds / "meta/info.json");
  EXPECT_EQ(info["total_episodes"], 3);
  EXPECT_EQ(info["features"]["observation.images.head"]["info"]["video.codec"], "h264");
  EXPECT_EQ(run({"check", ds.string()}, &out, "egomi_dataset"), 0) << out;
}

TEST_F(Convert, AnEpisodeOfTheLongestAcceptedLengthConvertsInBoundedMemory) {
  // 900 s (max_length_s is 1000) of VR at 90 Hz, grippers and one small camera: the streams
  // are what grows with the length; frames stay in bounded queues.
  const fs::path raw = root_ / "raw_long", ds = root_ / "ds_long";
  fs::create_directories(raw);
  egomi::convert::test::EpisodeScript s;
  s.duration_s = 900.0;
  s.cameras = {"head"};
  egomi::convert::test::record_episode(raw.string(), s);
  Process p(project_binary("egomi_convert"), {raw.string(), ds.string(), "--jobs", "1", "--codec", "h264", "--no-remux"});
  ASSERT_EQ(p.wait_exit(300.0), std::optional<int>(0)) << p.stderr_text();
  EXPECT_EQ(read_json(ds / "meta/info.json")["total_frames"], 27001);
  ASSERT_TRUE(p.max_rss_kib().has_value());
  EXPECT_LT(*p.max_rss_kib(), 1024L * 1024L) << "KiB";
  std::printf("[ info     ] 900 s episode converted with a peak of %ld MiB\n", *p.max_rss_kib() / 1024);
}

TEST_F(Convert, TheProgressBarRedrawsOneLineWithAnEta) {
  const fs::path ds = root_ / "bar";
  Process p(project_binary("egomi_convert"), {raw_.string(), ds.string(), "--progress", "bar", "--codec", "h264", "--config", (root_ / "convert.yaml").string()});
  ASSERT_EQ(p.wait_exit(300.0), std::optional<int>(0)) << p.stderr_text();
  const std::string err = p.stderr_text();
  EXPECT_NE(err.find("\r\033[K["), std::string::npos);
  EXPECT_NE(err.find("9/9 episodes, 7 rejected"), std::string::npos) << err;
  EXPECT_NE(err.find("ETA"), std::string::npos);
}

TEST_F(Convert, ResumingWithOtherSettingsIsRefused) {
  std::string out;
  EXPECT_EQ(run({raw_.string(), dataset_.string(), "--codec", "h264"}, &out), 1);
  EXPECT_NE(out.find("other settings"), std::string::npos) << out;
  EXPECT_EQ(run({raw_.string(), (root_ / "x").string(), "--shard", "2/2"}, &out), 2);
  EXPECT_NE(out.find("--shard"), std::string::npos) << out;
  EXPECT_EQ(run({}, &out), 2) << "no arguments";
  EXPECT_NE(out.find("raw_dir is required"), std::string::npos) << out;
  EXPECT_EQ(run({"--help"}, &out), 0);
}

TEST_F(Convert, OpenpiModuleRoundTripsDatasetRows) {
  if (std::system("/usr/bin/python3 -c 'import numpy' 2>/dev/null") != 0) GTEST_SKIP() << "python3-numpy missing";
  std::string error;
  const auto file = egomi::parquet::read_parquet_file((dataset_ / egomi::convert::data_file(0)).string(), &error);
  ASSERT_TRUE(file) << error;
  const auto& state = file->columns[static_cast<std::size_t>(file->find("observation.state"))].floats;
  const auto& action = file->columns[static_cast<std::size_t>(file->find("action"))].floats;
  // openpi's loader gives the state at t and the 40 actions from t on.
  json cases = json::array();
  for (std::size_t t : {0u, 100u, 250u}) {
    json s(std::vector<float>(state.begin() + static_cast<std::ptrdiff_t>(t * 29), state.begin() + static_cast<std::ptrdiff_t>(t * 29 + 29)));
    json chunk = json::array();
    for (std::size_t k = t; k < t + 40; ++k) {
      chunk.push_back(std::vector<float>(action.begin() + static_cast<std::ptrdiff_t>(k * 29), action.begin() + static_cast<std::ptrdiff_t>(k * 29 + 29)));
    }
    cases.push_back({{"state", s}, {"actions", chunk}});
  }
  const fs::path in = root_ / "openpi_cases.json";
  std::ofstream(in) << cases.dump();
  Process py("/usr/bin/python3", {(fs::path(EGOMI_SOURCE_DIR) / "tests/integration/capture_convert/openpi_round_trip.py").string(), in.string()},
             {{"PYTHONPATH", (fs::path(EGOMI_SOURCE_DIR) / "policy_gateway/python").string()}});
  ASSERT_EQ(py.wait_exit(60.0), std::optional<int>(0)) << py.stdout_text() << py.stderr_text();
  EXPECT_NE(py.stdout_text().find("3 cases round-tripped"), std::string::npos) << py.stdout_text();
}

}  // namespace
