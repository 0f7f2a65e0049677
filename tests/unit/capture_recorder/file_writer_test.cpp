// FileWriter and StreamWriter: buffering, whole lines per write(2), the sticky first error
// with errno text (injected ENOSPC through the SysIo seam, and the real /dev/full).
#include <gtest/gtest.h>

#include "capture_svc/recorder/file_writer.hpp"
#include "capture_svc/recorder/recorder_error.hpp"
#include "capture_svc/recorder/stream_writer.hpp"
#include "tests/unit/capture_recorder/test_util.hpp"

namespace egomi::recorder {
namespace {

// Records the size of every write(2) call.
class RecordingIo final : public SysIo {
 public:
  ssize_t write(int fd, const void* data, std::size_t size) override {
    sizes.push_back(size);
    return SysIo::write(fd, data, size);
  }
  std::vector<std::size_t> sizes;
};

TEST(FileWriter, BuffersAndFlushesWholeAppends) {
  test::TempDir dir;
  auto io = std::make_shared<RecordingIo>();
  FileWriter w = FileWriter::create(dir.path() + "/a.csv", io, 16);
  EXPECT_TRUE(w.append("0123456789\n"));   // 11 bytes, buffered
  EXPECT_TRUE(io->sizes.empty());
  EXPECT_TRUE(w.append("abcdefghij\n"));   // does not fit: the first line goes out alone
  ASSERT_EQ(io->sizes.size(), 1U);
  EXPECT_EQ(io->sizes[0], 11U);
  EXPECT_TRUE(w.append("a line longer than the buffer\n"));  // written through
  EXPECT_TRUE(w.close());
  EXPECT_EQ(test::read_file(dir.path() + "/a.csv"), "0123456789\nabcdefghij\na line longer than the buffer\n");
  EXPECT_EQ(w.bytes(), 52U);
}

TEST(FileWriter, InjectedEnospcIsStickyAndNamesFileAndErrno) {
  test::TempDir dir;
  auto io = std::make_shared<test::FailingIo>(5, ENOSPC);
  FileWriter w = FileWriter::create(dir.path() + "/b.csv", io, 4);
  EXPECT_TRUE(w.append("abc"));
  EXPECT_FALSE(w.append("defghij"));
  EXPECT_FALSE(w.ok());
  EXPECT_EQ(w.error_errno(), ENOSPC);
  EXPECT_NE(w.error().find("b.csv"), std::string::npos) << w.error();
  EXPECT_NE(w.error().find("No space left on device"), std::string::npos) << w.error();
  EXPECT_FALSE(w.append("x"));
  EXPECT_FALSE(w.flush());
  EXPECT_FALSE(w.close());
}

TEST(FileWriter, DevFullReportsEnospc) {
  FileWriter w = FileWriter::create("/dev/full", nullptr, 8);
  w.append("hello world, this does not fit\n");
  w.flush();
  EXPECT_FALSE(w.ok());
  EXPECT_EQ(w.error_errno(), ENOSPC) << w.error();
}

TEST(FileWriter, OpenFailureThrowsWithErrno) {
  try {
    FileWriter::create("/nonexistent_dir_egomi/x", nullptr);
    FAIL() << "no throw";
  } catch (const RecorderError& e) {
    EXPECT_NE(std::string(e.what()).find("No such file or directory"), std::string::npos) << e.what();
  }
}

TEST(FileWriter, MovedFromOwnsNothing) {
  test::TempDir dir;
  FileWriter a = FileWriter::create(dir.path() + "/m", nullptr);
  a.append("x\n");
  FileWriter b = std::move(a);
  EXPECT_FALSE(a.is_open());  // NOLINT(bugprone-use-after-move): checking the moved-from state
  EXPECT_TRUE(b.close());
  EXPECT_EQ(test::read_file(dir.path() + "/m"), "x\n");
}

TEST(StreamWriter, HeaderRowsAndTimedFlush) {
  test::TempDir dir;
  const std::string path = dir.path() + "/s.csv";
  StreamWriter s(path, "a,b\n", nullptr);
  EXPECT_EQ(test::read_file(path), "a,b\n");  // header is written at once
  EXPECT_TRUE(s.append_line("1,2\n", 1'000));
  EXPECT_TRUE(s.flush_if_due(1'000 + 50, 100));
  EXPECT_EQ(test::read_file(path), "a,b\n");  // not due yet
  EXPECT_TRUE(s.flush_if_due(1'000 + 100, 100));
  EXPECT_EQ(test::read_file(path), "a,b\n1,2\n");
  EXPECT_EQ(s.rows(), 1U);
  EXPECT_TRUE(s.finish());
}

TEST(StreamWriter, DevFullStreamFails) {
  StreamWriter s("/dev/full", "a,b\n", nullptr);
  EXPECT_FALSE(s.ok());
  EXPECT_FALSE(s.append_line("1,2\n", 0));
  EXPECT_NE(s.error().find("No space left on device"), std::string::npos) << s.error();
}

}  // namespace
}  // namespace egomi::recorder
