// Golden text of the stream files: headers, rows, number formatting, episode names.
#include <gtest/gtest.h>

#include <algorithm>

#include "capture_svc/recorder/episode_files.hpp"
#include "capture_svc/recorder/stream_rows.hpp"

namespace egomi::recorder {
namespace {

TEST(CsvLine, ShortestRoundTripNumbers) {
  CsvLine l;
  l.add(0.1).add(1.0F / 3.0F).add(int64_t{-12}).add(uint8_t{7}).add(true).add(1e-300);
  EXPECT_EQ(l.finish(), "0.1,0.33333334,-12,7,1,1e-300\n");
}

TEST(StreamRows, GripperGolden) {
  EXPECT_EQ(gripper_csv_header(), "stamp_ns,seq,activated,closure,current_A,object,fault_code\n");
  GripperSample g;
  g.stamp_ns = 1700000000123456789;
  g.seq = 42;
  g.activated = true;
  g.closure = 0.5F;
  g.current_A = 0.25F;
  g.object = 3;
  g.fault_code = 0;
  CsvLine l;
  gripper_csv_row(l, g);
  EXPECT_EQ(l.finish(), "1700000000123456789,42,1,0.5,0.25,3,0\n");
}

TEST(StreamRows, VrColumnsMatchHeader) {
  const std::string h = vr_csv_header();
  EXPECT_EQ(h.rfind("stamp_ns,display_time_ns,seq,head_tracked,head_px_m,", 0), 0U) << h;
  EXPECT_NE(h.find(",right_thumb_y\n"), std::string::npos) << h;
  VrSample s;
  s.stamp_ns = 5;
  s.left.buttons = 16;
  s.left.trigger = 0.75F;
  CsvLine l;
  vr_csv_row(l, s);
  const std::string row(l.finish());
  EXPECT_EQ(std::count(h.begin(), h.end(), ','), std::count(row.begin(), row.end(), ','));
  EXPECT_EQ(std::count(h.begin(), h.end(), ','), 3 + 7 + 2 * 13);
  EXPECT_EQ(row.rfind("5,0,0,0,0,0,0,0,0,0,1,", 0), 0U) << row;
}

TEST(StreamRows, EeAndFrames) {
  const std::string h = ee_csv_header();
  EXPECT_EQ(std::count(h.begin(), h.end(), ','), 2 + 29);
  EXPECT_NE(h.find(",ee_28\n"), std::string::npos);
  EXPECT_EQ(frames_csv_header(), "frame_index,stamp_ns,pts\n");
  CsvLine l;
  frames_csv_row(l, 3, 1000, 9000);
  EXPECT_EQ(l.finish(), "3,1000,9000\n");
}

TEST(EpisodeFiles, NameAndIsoTime) {
  // 2026-12-13T02:15:00.5Z
  const int64_t t = 1797128100'500000000;
  EXPECT_EQ(episode_name(t, 7), "episode_20261213T021500Z_000007");
  EXPECT_EQ(utc_iso8601(t), "2026-12-13T02:15:00.500000000Z");
  EXPECT_EQ(parent_dir("/a/b/c"), "/a/b");
  EXPECT_EQ(parent_dir("c"), ".");
}

}  // namespace
}  // namespace egomi::recorder
