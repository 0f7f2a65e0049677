// The recorder under kill -9: a process records two complete episodes and is killed in
// the middle of the third. Every complete episode must be intact (meta.json, line-complete
// streams, videos decoding with as many frames as their frames.csv rows), the killed one
// recognisable by its `.partial` name, with a readable meta.json saying complete: false,
// complete stream lines up to the kill and a video that decodes up to its last fragment.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "capture_svc/recorder/episode_check.hpp"
#include "tests/support/dds_harness.hpp"
#include "tests/support/process.hpp"

namespace egomi::testing {
namespace {

namespace fs = std::filesystem;

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class RecorderCrash : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("egomi-rec-crash-" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(RecorderCrash, KillNineMidEpisodeKeepsEarlierEpisodesIntact) {
  Process p(project_binary("egomi_recorder_crash_helper"), {dir_.string(), "2", "1.5"});
  ASSERT_TRUE(p.wait_for_output("crash-helper started ", 60.0)) << p.stderr_text();
  // Let the third episode run long enough to have flushed lines and a first video fragment.
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  ASSERT_TRUE(p.running()) << p.stderr_text();
  p.kill();

  std::vector<fs::path> complete;
  std::vector<fs::path> partial;
  for (const auto& e : fs::directory_iterator(dir_)) {
    (e.path().extension() == ".partial" ? partial : complete).push_back(e.path());
  }
  ASSERT_EQ(complete.size(), 2U);
  ASSERT_EQ(partial.size(), 1U);
  for (const auto& c : complete) {
    const recorder::EpisodeCheck check = recorder::check_episode(c.string());
    EXPECT_TRUE(check.intact) << c << ": " << (check.problems.empty() ? "" : check.problems.front());
    ASSERT_EQ(check.cameras.size(), 2U);
    for (const auto& cam : check.cameras) {
      EXPECT_GE(cam.decoded_frames, 30) << c << " " << cam.name;  // ~45 frames in 1.5 s
      EXPECT_EQ(cam.decoded_frames, static_cast<int64_t>(cam.rows));
      EXPECT_EQ(cam.width_px, 160);
    }
    EXPECT_GE(check.streams[0].rows, 100U);  // vr at 90 Hz for 1.5 s
    const auto meta = nlohmann::json::parse(read_all((c / "meta.json").string()));
    EXPECT_EQ(meta["complete"], true);
  }
  // The killed episode: recognisable and salvageable.
  const fs::path killed = partial.front();
  EXPECT_TRUE(killed.filename().string().rfind("episode_", 0) == 0) << killed;
  const auto meta = nlohmann::json::parse(read_all((killed / "meta.json").string()), nullptr, false);
  ASSERT_FALSE(meta.is_discarded());
  EXPECT_EQ(meta["complete"], false);
  EXPECT_TRUE(meta["stop_stamp_ns"].is_null());
  const recorder::EpisodeCheck check = recorder::check_episode(killed.string());
  EXPECT_TRUE(check.partial);
  EXPECT_TRUE(check.meta_ok);
  EXPECT_FALSE(check.intact);
  EXPECT_TRUE(check.problems.empty()) << check.problems.front();  // no malformed line
  EXPECT_GE(check.streams[0].rows, 90U);  // at most the last flush period lost of ~2.5 s
  ASSERT_EQ(check.cameras.size(), 2U);
  for (const auto& cam : check.cameras) {
    EXPECT_GE(cam.decoded_frames, 1) << cam.name;
    EXPECT_LE(cam.decoded_frames, static_cast<int64_t>(cam.rows)) << cam.name;
  }
}

}  // namespace
}  // namespace egomi::testing
