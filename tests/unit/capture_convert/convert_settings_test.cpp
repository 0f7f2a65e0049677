// Conversion settings: the shipped config's convert section, strict keys, the fingerprint
// that pins a dataset's settings; CSV reading errors name the file and line.
#include <gtest/gtest.h>

#include <fstream>

#include "capture_svc/convert/convert_settings.hpp"
#include "capture_svc/convert/csv_reader.hpp"
#include "raw_episode_builder.hpp"
#include "services/config/config_error.hpp"

namespace egomi::convert {
namespace {

TEST(ConvertSettings, ShippedConfigLoadsWithTheDefaults) {
  const ConvertSettings s = load_convert_settings(EGOMI_SOURCE_DIR "/deploy/config/capture_svc.yaml", {});
  EXPECT_EQ(settings_fingerprint(s), settings_fingerprint(ConvertSettings{}))
      << "deploy/config/capture_svc.yaml's convert section and the built-in defaults differ";
}

TEST(ConvertSettings, UnknownKeysAndBadValuesAreErrors) {
  test::TempDir dir;
  const std::string f = dir.path() + "/c.yaml";
  std::ofstream(f) << "convert:\n  validation:\n    max_frame_gap_period: 2\n";
  EXPECT_THROW(load_convert_settings(f, {}), config::ConfigError);
  std::ofstream(f, std::ios::trunc) << "convert:\n  codec: vp9\n";
  EXPECT_THROW(load_convert_settings(f, {}), config::ConfigError);
  std::ofstream(f, std::ios::trunc) << "convert:\n  fps: 15\n  codec: h264\n";
  const ConvertSettings s = load_convert_settings(f, {});
  EXPECT_EQ(s.fps, 15);
  EXPECT_EQ(s.codec, OutputCodec::kH264);
}

TEST(ConvertSettings, FingerprintChangesWithEverySettingThatChangesTheDataset) {
  const std::string base = settings_fingerprint({});
  ConvertSettings a;
  a.validation.max_step_rotation_rad = 0.3;
  ConvertSettings b;
  b.rot6d_layout = math::Rot6dLayout::kRows;
  ConvertSettings c;
  c.allow_remux = false;
  for (const ConvertSettings& s : {a, b, c}) EXPECT_NE(settings_fingerprint(s), base);
}

TEST(CsvReader, ErrorsNameTheFileLineAndColumn) {
  test::TempDir dir;
  const std::string f = dir.path() + "/s.csv";
  std::ofstream(f) << "stamp_ns,closure\n1,0.5\n2,abc\n";
  CsvReadResult r = read_csv(f, {"stamp_ns"});
  EXPECT_FALSE(r.table);
  EXPECT_NE(r.error.find("line 3, column closure: not a number: 'abc'"), std::string::npos) << r.error;
  std::ofstream(f, std::ios::trunc) << "stamp_ns,closure\n1,0.5\n2,0.6";
  EXPECT_NE(read_csv(f, {}).error.find("line 3 is not terminated"), std::string::npos);
  std::ofstream(f, std::ios::trunc) << "stamp_ns,closure\n1,0.5,7\n";
  EXPECT_NE(read_csv(f, {}).error.find("more than 2 fields"), std::string::npos);
  std::ofstream(f, std::ios::trunc) << "stamp_ns,closure\n1,nan\n1700000000000000001,-inf\n";
  r = read_csv(f, {"closure"});
  ASSERT_TRUE(r.table) << r.error;
  EXPECT_TRUE(std::isnan(r.table->number(0, 1)));
  EXPECT_EQ(r.table->integer(1, 0), 1700000000000000001);  // int64 stamps stay exact
  EXPECT_NE(read_csv(f, {"trigger"}).error.find("no column 'trigger'"), std::string::npos);
}

}  // namespace
}  // namespace egomi::convert
