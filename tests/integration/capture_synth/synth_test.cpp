// egomi_synth as a user runs it: episodes of both tasks come out complete and pass the raw
// episode check (egomi_record check), the memory task's recorded head looks 90 degrees left no
// faster than 2.1 rad/s, the same seed gives the same episode (every value but the absolute
// start time), faults show in the files (untracked rows, fewer frames, a shorter episode).
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/process.hpp"

namespace {

namespace fs = std::filesystem;
using egomi::testing::Process;

class Synth : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("egomi-synth-test-" + std::to_string(getpid()) + "-" +
                                          ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  // Runs egomi_synth into root_/dir; returns the episode folders it made.
  std::vector<fs::path> synth(const std::string& dir, std::vector<std::string> args) {
    args.insert(args.end(), {"--output", (root_ / dir).string(), "--speed", "8", "--width", "160", "--height", "120"});
    Process p(egomi::testing::project_binary("egomi_synth"), args);
    EXPECT_EQ(p.wait_exit(120.0), std::optional<int>(0)) << p.stderr_text();
    std::vector<fs::path> out;
    if (!fs::exists(root_ / dir)) return out;
    for (const auto& e : fs::directory_iterator(root_ / dir)) out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
  }
  static std::vector<std::vector<std::string>> csv(const fs::path& file) {
    std::ifstream in(file);
    std::vector<std::vector<std::string>> rows;
    std::string line;
    while (std::getline(in, line)) {
      std::vector<std::string> cells;
      std::stringstream ss(line);
      std::string c;
      while (std::getline(ss, c, ',')) cells.push_back(c);
      rows.push_back(cells);
    }
    return rows;
  }
  // vr.csv with the two time columns made relative to the first row.
  static std::vector<std::vector<std::string>> relative_vr(const fs::path& episode) {
    auto rows = csv(episode / "streams" / "vr.csv");
    if (rows.size() < 2) return rows;
    const long long t0 = std::stoll(rows[1][0]);
    for (std::size_t i = 1; i < rows.size(); ++i) {
      rows[i][0] = std::to_string(std::stoll(rows[i][0]) - t0);
      rows[i][1] = std::to_string(std::stoll(rows[i][1]) - t0);
    }
    return rows;
  }
  static std::size_t column(const std::vector<std::vector<std::string>>& rows, const std::string& name) {
    const auto it = std::find(rows[0].begin(), rows[0].end(), name);
    return static_cast<std::size_t>(it - rows[0].begin());
  }

  // The recorded head's largest yaw (rad) and largest angular speed between rows (rad/s).
  struct HeadMotion {
    double max_yaw_rad = 0.0;
    double max_speed_rad_per_s = 0.0;
  };
  static HeadMotion head_motion(const fs::path& episode) {
    const auto rows = csv(episode / "streams" / "vr.csv");
    HeadMotion m;
    if (rows.empty() || column(rows, "head_qx") + 3 >= rows[0].size()) {
      ADD_FAILURE() << "no head_qx .. head_qw columns in " << episode;
      return m;
    }
    const std::size_t qx = column(rows, "head_qx");
    Eigen::Quaterniond prev;
    long long prev_ns = 0;
    for (std::size_t i = 1; i < rows.size(); ++i) {
      const Eigen::Quaterniond q(std::stod(rows[i][qx + 3]), std::stod(rows[i][qx]), std::stod(rows[i][qx + 1]),
                                 std::stod(rows[i][qx + 2]));
      const Eigen::Vector3d x = q.normalized().toRotationMatrix().col(0);
      m.max_yaw_rad = std::max(m.max_yaw_rad, std::atan2(x.y(), x.x()));
      const long long ns = std::stoll(rows[i][0]);
      if (i > 1 && ns > prev_ns) {
        m.max_speed_rad_per_s = std::max(m.max_speed_rad_per_s, prev.angularDistance(q) / ((ns - prev_ns) * 1e-9));
      }
      prev = q;
      prev_ns = ns;
    }
    return m;
  }

  fs::path root_;
};

TEST_F(Synth, BothTasksGiveCompleteEpisodesThatPassTheCheck) {
  for (const char* task : {"tabletop_transfer", "memory"}) {
    const auto episodes = synth(task, {"--task", task, "--seed", "5"});
    ASSERT_EQ(episodes.size(), 1u) << task;
    EXPECT_EQ(episodes[0].extension(), "") << "not renamed from .partial: " << episodes[0];
    for (const char* cam : {"head", "wrist_left", "wrist_right"}) {
      EXPECT_TRUE(fs::exists(episodes[0] / "cameras" / (std::string(cam) + ".mp4"))) << cam;
    }
    Process check(egomi::testing::project_binary("egomi_record"), {"check", episodes[0].string()});
    EXPECT_EQ(check.wait_exit(60.0), std::optional<int>(0)) << check.stdout_text() << check.stderr_text();
    if (std::string(task) == "memory") {
      const HeadMotion m = head_motion(episodes[0]);
      EXPECT_NEAR(m.max_yaw_rad, M_PI / 2, 5.0 * M_PI / 180.0) << "looks left at the side table";
      EXPECT_LE(m.max_speed_rad_per_s, 2.1);
      EXPECT_GE(m.max_speed_rad_per_s, 1.8);
    }
  }
}

TEST_F(Synth, TheSameSeedGivesTheSameEpisode) {
  const auto a = synth("a", {"--task", "memory", "--seed", "9"});
  const auto b = synth("b", {"--task", "memory", "--seed", "9"});
  const auto c = synth("c", {"--task", "memory", "--seed", "10"});
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  ASSERT_EQ(c.size(), 1u);
  const auto va = relative_vr(a[0]);
  EXPECT_GT(va.size(), 500u);
  EXPECT_EQ(va, relative_vr(b[0]));
  EXPECT_NE(va, relative_vr(c[0]));
  EXPECT_EQ(csv(a[0] / "cameras" / "head.frames.csv").size(), csv(b[0] / "cameras" / "head.frames.csv").size());
}

TEST_F(Synth, FaultsShowInTheEpisode) {
  const auto clean = synth("clean", {"--task", "tabletop_transfer", "--seed", "4"});
  const auto faulty = synth("faulty", {"--task", "tabletop_transfer", "--seed", "4", "--fault", "tracking_glitch",
                                       "--fault", "dropped_frames", "--fault", "cutoff"});
  ASSERT_EQ(clean.size(), 1u);
  ASSERT_EQ(faulty.size(), 1u);
  const auto vr_clean = csv(clean[0] / "streams" / "vr.csv");
  const auto vr_faulty = csv(faulty[0] / "streams" / "vr.csv");
  EXPECT_LT(vr_faulty.size(), vr_clean.size() * 0.7) << "cut off at 60 %";
  const std::size_t tracked = column(vr_faulty, "right_tracked");
  ASSERT_LT(tracked, vr_faulty[0].size());
  std::size_t untracked = 0;
  for (std::size_t i = 1; i < vr_faulty.size(); ++i) untracked += vr_faulty[i][tracked] == "0";
  EXPECT_EQ(untracked, 30u) << "two glitches of 15 frames";
  // Dropped frames: fewer head frames than the clean run's first 60 %.
  const auto frames_faulty = csv(faulty[0] / "cameras" / "head.frames.csv").size();
  const auto frames_clean = csv(clean[0] / "cameras" / "head.frames.csv").size();
  EXPECT_LT(frames_faulty, 0.6 * static_cast<double>(frames_clean) - 1);
}

}  // namespace
