// The page's static files: "/" is index.html, plain names map under the root, anything
// that could leave it (.., hidden names, escapes, backslashes, a symlink out) is refused.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "capture_svc/vr/static_files.hpp"

namespace egomi::capture {
namespace {

class StaticFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("egomi-vr-static-" + std::to_string(getpid()));
    std::filesystem::create_directories(dir_ / "web/lib");
    std::ofstream(dir_ / "web/index.html") << "<html>";
    std::ofstream(dir_ / "web/lib/a.js") << "export {}";
    std::ofstream(dir_ / "secret.txt") << "no";
    std::filesystem::create_symlink(dir_ / "secret.txt", dir_ / "web/link.txt");
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(StaticFilesTest, MapsPlainTargets) {
  const StaticFiles files(dir_ / "web");
  EXPECT_EQ(files.resolve("/"), dir_ / "web/index.html");
  EXPECT_EQ(files.resolve("/?xr=fake"), dir_ / "web/index.html");
  EXPECT_EQ(files.resolve("/lib/a.js"), dir_ / "web/lib/a.js");
  EXPECT_EQ(files.resolve("/vr.js#x"), dir_ / "web/vr.js");
  EXPECT_EQ(files.read(*files.resolve("/")), "<html>");
  EXPECT_EQ(files.read(*files.resolve("/lib/a.js")), "export {}");
  EXPECT_FALSE(files.read(*files.resolve("/missing.js")).has_value());
  EXPECT_FALSE(files.read(dir_ / "web/lib").has_value());
}

TEST_F(StaticFilesTest, RefusesEverythingElse) {
  const StaticFiles files(dir_ / "web");
  for (const char* t : {"", "index.html", "/..", "/../secret.txt", "/lib/../../secret.txt", "/./index.html",
                        "//index.html", "/lib/", "/.hidden", "/%2e%2e/secret.txt", "/lib\\a.js", "/a b",
                        "http://x/index.html"}) {
    EXPECT_FALSE(files.resolve(t).has_value()) << t;
  }
  EXPECT_FALSE(files.resolve(std::string_view("/a\0b", 4)).has_value());
  // A symlink that leaves the root is not served.
  ASSERT_TRUE(files.resolve("/link.txt").has_value());
  EXPECT_FALSE(files.read(*files.resolve("/link.txt")).has_value());
}

TEST_F(StaticFilesTest, ContentTypes) {
  EXPECT_EQ(StaticFiles::content_type("a/index.html"), "text/html; charset=utf-8");
  EXPECT_EQ(StaticFiles::content_type("vr.js"), "text/javascript; charset=utf-8");
  EXPECT_EQ(StaticFiles::content_type("x.bin"), "application/octet-stream");
}

}  // namespace
}  // namespace egomi::capture
