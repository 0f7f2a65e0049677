// EpisodeRecorder end to end in-process: a complete episode (partial -> complete rename,
// every file read back), meta.json, sample refusal while idle, rejected and dropped frames,
// an injected ENOSPC that stops the episode with a clear error and leaves earlier episodes
// intact, and a start on an unwritable folder.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <thread>

#include "capture_svc/recorder/episode_check.hpp"
#include "capture_svc/recorder/episode_recorder.hpp"
#include "capture_svc/recorder/recorder_error.hpp"
#include "tests/unit/capture_recorder/test_util.hpp"

namespace egomi::recorder {
namespace {

namespace fs = std::filesystem;

const EpisodeMeta kNoMeta;  // a named default (a braced temporary trips GCC 12's -Wmaybe-uninitialized)

RecorderOptions small_options(const std::string& dir, std::shared_ptr<SysIo> io = nullptr) {
  RecorderOptions o;
  o.output_dir = dir + "/episodes";
  o.cameras = {{"head", 30.0, 0, 0}, {"wrist_left", 30.0, 64, 48}};
  o.queue_frames = 64;
  o.flush_period_s = 0.05;
  o.io = std::move(io);
  return o;
}

void feed(EpisodeRecorder& rec, int frames, int64_t t0) {
  for (int i = 0; i < frames; ++i) {
    const int64_t stamp = t0 + i * 33'333'333;
    const auto head = test::synthetic_rgb(96, 64, i);
    const auto wrist = test::synthetic_rgb(64, 48, i);
    rec.add_frame("head", test::view_of(head, 96, 64, stamp));
    rec.add_frame("wrist_left", test::view_of(wrist, 64, 48, stamp));
    for (int k = 0; k < 3; ++k) {
      VrSample v;
      v.stamp_ns = stamp + k * 11'111'111;
      v.seq = static_cast<uint32_t>(i * 3 + k);
      v.right.trigger = 0.5F;
      rec.add_vr(v);
    }
    GripperSample g;
    g.stamp_ns = stamp;
    g.closure = 0.1F;
    rec.add_gripper(Side::kLeft, g);
    rec.add_gripper(Side::kRight, g);
    EeSample e;
    e.stamp_ns = stamp;
    rec.add_ee(e);
  }
}

TEST(EpisodeRecorder, CompleteEpisodeIsRenamedAndReadsBack) {
  test::TempDir dir;
  EpisodeRecorder rec(small_options(dir.path()));
  EXPECT_FALSE(rec.add_vr(VrSample{}));  // idle: ignored
  EpisodeMeta meta;
  meta.task_prompt = "pick up the can";
  meta.rig.X_HC.position_m = {0.0, 0.0, 0.1};
  meta.start_source = "test";
  const std::string partial = rec.start(meta);
  EXPECT_TRUE(partial.ends_with(".partial")) << partial;
  EXPECT_TRUE(fs::is_directory(partial));
  EXPECT_THROW(rec.start(meta), RecorderError);
  feed(rec, 30, 1'800'000'000'000'000'000);
  const StopResult r = rec.stop();
  ASSERT_TRUE(r.complete) << r.error;
  EXPECT_FALSE(fs::exists(partial));
  EXPECT_EQ(r.path + ".partial", partial);
  const EpisodeCheck c = check_episode(r.path);
  EXPECT_TRUE(c.intact) << (c.problems.empty() ? "" : c.problems.front());
  ASSERT_EQ(c.cameras.size(), 2U);
  EXPECT_EQ(c.cameras[0].decoded_frames, 30);
  EXPECT_EQ(c.cameras[0].width_px, 96);
  EXPECT_EQ(c.cameras[1].decoded_frames, 30);
  EXPECT_EQ(c.streams[0].rows, 90U);
  const auto j = nlohmann::json::parse(test::read_file(r.path + "/meta.json"));
  EXPECT_EQ(j["format_version"], 1);
  EXPECT_EQ(j["task_prompt"], "pick up the can");
  EXPECT_EQ(j["complete"], true);
  EXPECT_FALSE(j["software_version"].get<std::string>().empty());
  EXPECT_EQ(j["rig_calibration"]["X_HC"]["position_m"][2], 0.1);
  EXPECT_EQ(j["cameras"][0]["frames_dropped"], 0);
  EXPECT_EQ(j["cameras"][0]["codec"], "h264");
  EXPECT_TRUE(j["stop_stamp_ns"].is_number());
  EXPECT_EQ(rec.status().episodes_completed, 1U);
  EXPECT_FALSE(rec.stop().was_recording);
}

TEST(EpisodeRecorder, SequenceNumbersContinueAcrossRecorders) {
  test::TempDir dir;
  std::string first;
  {
    EpisodeRecorder rec(small_options(dir.path()));
    rec.start(kNoMeta);
    first = rec.stop().episode;
  }
  EpisodeRecorder rec(small_options(dir.path()));
  rec.start(kNoMeta);
  const std::string second = rec.stop().episode;
  EXPECT_TRUE(first.ends_with("_000000")) << first;
  EXPECT_TRUE(second.ends_with("_000001")) << second;
}

TEST(EpisodeRecorder, WrongSizeAndBadFramesAreRejected) {
  test::TempDir dir;
  EpisodeRecorder rec(small_options(dir.path()));
  rec.start(kNoMeta);
  const auto px = test::synthetic_rgb(96, 64, 0);
  EXPECT_TRUE(rec.add_frame("head", test::view_of(px, 96, 64, 1)));
  EXPECT_FALSE(rec.add_frame("head", test::view_of(px, 64, 48, 2)));   // size changed
  EXPECT_FALSE(rec.add_frame("wrist_left", test::view_of(px, 96, 64, 2)));  // spec is 64x48
  EXPECT_FALSE(rec.add_frame("head", test::view_of(px, 95, 64, 3)));   // odd
  EXPECT_FALSE(rec.add_frame("nope", test::view_of(px, 96, 64, 3)));
  FrameView null_frame = test::view_of(px, 96, 64, 4);
  null_frame.data = nullptr;
  EXPECT_FALSE(rec.add_frame("head", null_frame));
  const auto st = rec.status();
  EXPECT_EQ(st.cameras[0].second.rejected, 3U);
  EXPECT_EQ(st.cameras[1].second.rejected, 1U);
  EXPECT_TRUE(rec.stop().complete);
}

TEST(EpisodeRecorder, FullQueueDropsAndCounts) {
  test::TempDir dir;
  RecorderOptions o = small_options(dir.path());
  o.cameras = {{"head", 30.0, 640, 480}};
  o.queue_frames = 2;
  EpisodeRecorder rec(o);
  rec.start(kNoMeta);
  const auto px = test::synthetic_rgb(640, 480, 0);
  int accepted = 0;
  for (int i = 0; i < 50; ++i) accepted += rec.add_frame("head", test::view_of(px, 640, 480, i * 1000)) ? 1 : 0;
  const StopResult r = rec.stop();
  ASSERT_TRUE(r.complete) << r.error;
  const auto& k = r.last.cameras[0].second;
  EXPECT_EQ(k.received, 50U);
  EXPECT_EQ(k.dropped + k.encoded, 50U);
  EXPECT_EQ(k.encoded, static_cast<uint64_t>(accepted));
  EXPECT_GT(k.dropped, 0U);  // 50 VGA frames offered at once cannot fit in 2 slots
  const auto j = nlohmann::json::parse(test::read_file(r.path + "/meta.json"));
  EXPECT_EQ(j["cameras"][0]["frames_dropped"], k.dropped);
  EXPECT_TRUE(check_episode(r.path).intact);
}

TEST(EpisodeRecorder, EnospcStopsEpisodeKeepsPartialAndEarlierEpisodes) {
  test::TempDir dir;
  auto io = std::make_shared<test::FailingIo>(int64_t{1} << 40, ENOSPC);
  EpisodeRecorder rec(small_options(dir.path(), io));
  rec.start(kNoMeta);
  feed(rec, 10, 1'800'000'000'000'000'000);
  const StopResult first = rec.stop();
  ASSERT_TRUE(first.complete) << first.error;

  rec.start(kNoMeta);
  feed(rec, 5, 1'800'000'010'000'000'000);
  io->set_budget(1000);  // the disk fills up mid-episode
  bool refused = false;
  for (int i = 0; i < 200 && !refused; ++i) {
    feed(rec, 1, 1'800'000'020'000'000'000 + i * 40'000'000LL);
    refused = rec.status().state == RecorderState::kFailed;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(refused);
  const RecorderStatus st = rec.status();
  EXPECT_NE(st.error.find("No space left on device"), std::string::npos) << st.error;
  EXPECT_FALSE(rec.add_vr(VrSample{}));
  const StopResult second = rec.stop();
  EXPECT_TRUE(second.was_recording);
  EXPECT_FALSE(second.complete);
  EXPECT_TRUE(second.path.ends_with(".partial")) << second.path;
  EXPECT_TRUE(fs::is_directory(second.path));
  EXPECT_NE(second.error.find("No space left on device"), std::string::npos);
  EXPECT_EQ(rec.status().episodes_failed, 1U);
  // The earlier episode is untouched.
  EXPECT_TRUE(check_episode(first.path).intact);
  // The disk has room again: recording goes on.
  io->set_budget(int64_t{1} << 40);
  rec.start(kNoMeta);
  feed(rec, 3, 1'800'000'030'000'000'000);
  EXPECT_TRUE(rec.stop().complete);
}

TEST(EpisodeRecorder, StartOnUnwritableFolderThrowsWithErrno) {
  RecorderOptions o;
  o.output_dir = "/proc/egomi_no_such_dir";
  EpisodeRecorder rec(o);
  try {
    rec.start(kNoMeta);
    FAIL() << "no throw";
  } catch (const RecorderError& e) {
    EXPECT_NE(std::string(e.what()).find("/proc/egomi_no_such_dir"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(rec.recording());
}

TEST(EpisodeRecorder, ConcurrentProducers) {
  test::TempDir dir;
  EpisodeRecorder rec(small_options(dir.path()));
  rec.start(kNoMeta);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&rec, t] {
      for (int i = 0; i < 200; ++i) {
        VrSample v;
        v.stamp_ns = i;
        v.seq = static_cast<uint32_t>(t * 1000 + i);
        rec.add_vr(v);
      }
    });
  }
  for (auto& th : threads) th.join();
  const StopResult r = rec.stop();
  ASSERT_TRUE(r.complete);
  EXPECT_EQ(r.last.streams.vr_rows, 800U);
  const EpisodeCheck c = check_episode(r.path);
  EXPECT_TRUE(c.intact) << (c.problems.empty() ? "" : c.problems.front());
  EXPECT_EQ(c.streams[0].rows, 800U);
}

}  // namespace
}  // namespace egomi::recorder
