// Resize-with-pad geometry and layouts, episode chunks, and the configuration's errors.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <fstream>

#include "policy_gateway/episode.hpp"
#include "policy_gateway/gateway_config.hpp"
#include "policy_gateway/image_preprocessor.hpp"
#include "services/config/config.hpp"
#include "services/math/relative.hpp"

namespace egomi::gateway {
namespace {

TEST(ImagePreprocessorTest, WideFrameIsPaddedTopAndBottomInChw) {
  // 8x4 white BGR frame into 4x4: scaled to 4x2, rows 1-2 white, rows 0 and 3 black.
  std::vector<uint8_t> frame(8 * 4 * 3, 255);
  ImagePreprocessor p(4, 4, ImageLayout::kChw);
  std::vector<uint8_t> out;
  p.process(frame.data(), 8, 4, 8 * 3, 1, frame.size(), out);
  ASSERT_EQ(out.size(), 48U);
  EXPECT_EQ(p.shape(), (std::vector<int64_t>{3, 4, 4}));
  for (int c = 0; c < 3; ++c) {
    for (int y = 0; y < 4; ++y) {
      const uint8_t expected = (y == 1 || y == 2) ? 255 : 0;
      EXPECT_EQ(out[static_cast<std::size_t>(c * 16 + y * 4 + 1)], expected) << "c " << c << " y " << y;
    }
  }
}

TEST(ImagePreprocessorTest, BgrBecomesRgbInHwc) {
  std::vector<uint8_t> frame(2 * 2 * 3);
  for (std::size_t i = 0; i < frame.size(); i += 3) {
    frame[i] = 10;      // B
    frame[i + 1] = 20;  // G
    frame[i + 2] = 30;  // R
  }
  ImagePreprocessor p(2, 2, ImageLayout::kHwc);
  std::vector<uint8_t> out;
  p.process(frame.data(), 2, 2, 6, 1, frame.size(), out);
  EXPECT_EQ(out[0], 30);
  EXPECT_EQ(out[1], 20);
  EXPECT_EQ(out[2], 10);
}

TEST(ImagePreprocessorTest, InconsistentFrameThrows) {
  std::vector<uint8_t> frame(10);
  ImagePreprocessor p(4, 4, ImageLayout::kHwc);
  std::vector<uint8_t> out;
  EXPECT_THROW(p.process(frame.data(), 8, 4, 24, 0, frame.size(), out), std::invalid_argument);
  EXPECT_THROW(p.process(frame.data(), 1, 1, 3, 7, frame.size(), out), std::invalid_argument);
}

TEST(EpisodeTest, ChunkIsRelativeAndMapsBackToTheEpisode) {
  const Episode e = Episode::synthetic();
  const math::EeChunk rel = e.chunk_at(10, 40);
  ASSERT_EQ(rel.rows(), 40);
  const math::EeChunk abs = math::chunk_to_absolute(rel, e.frame(10), e.layout());
  for (int k = 0; k < 40; ++k) {
    EXPECT_LT((abs.row(k).transpose() - e.frame(10 + static_cast<std::size_t>(k))).norm(), 1e-9) << k;
  }
  EXPECT_EQ(e.nearest_frame(math::to_relative_input(e.frame(77), e.layout())), 77U);
}

TEST(EpisodeTest, FileRoundTripAndErrors) {
  const std::string path = ::testing::TempDir() + "/egomi-episode-" + std::to_string(getpid()) + ".txt";
  const Episode demo = Episode::synthetic();
  {
    std::ofstream out(path);
    out << "# two frames of the demo\nfps 30\nrot6d_layout columns\n";
    for (std::size_t i = 0; i < 2; ++i) {
      for (int k = 0; k < math::kEeDim; ++k) out << demo.frame(i)[k] << (k + 1 < math::kEeDim ? " " : "\n");
    }
  }
  const Episode e = Episode::load(path);
  EXPECT_EQ(e.size(), 2U);
  EXPECT_DOUBLE_EQ(e.fps(), 30.0);
  EXPECT_LT((e.frame(1) - demo.frame(1)).norm(), 1e-4);
  EXPECT_EQ(e.chunk_at(1, 3).rows(), 3);  // padded with the last frame
  std::ofstream(path) << "fps 25\n1 2 3\n";
  try {
    (void)Episode::load(path);
    FAIL() << "a short frame line was accepted";
  } catch (const std::runtime_error& ex) {
    EXPECT_NE(std::string(ex.what()).find(":2: expected 29 finite numbers"), std::string::npos) << ex.what();
  }
  std::ofstream(path) << "# no fps\n";
  EXPECT_THROW((void)Episode::load(path), std::runtime_error);
  std::remove(path.c_str());
}

TEST(GatewayConfigTest, DefaultsAndErrors) {
  const auto ok = config::ConfigFile::from_string("policy_gateway: {}\n", "t.yaml");
  const GatewayConfig c = read_gateway_config(ok.section("policy_gateway"));
  EXPECT_EQ(c.horizon, 40);
  EXPECT_EQ(c.image_layout, ImageLayout::kChw);
  EXPECT_EQ(c.ensemble.mode, EnsembleMode::kAct);
  const auto bad = config::ConfigFile::from_string(
      "policy_gateway:\n  server:\n    url: http://x\n", "t.yaml");
  EXPECT_THROW(read_gateway_config(bad.section("policy_gateway")), config::ConfigError);
  const auto typo = config::ConfigFile::from_string(
      "policy_gateway:\n  ensemble:\n    mdoe: act\n", "t.yaml");
  try {
    read_gateway_config(typo.section("policy_gateway"));
    typo.finish();
    FAIL() << "unknown key accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("mode"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace egomi::gateway
