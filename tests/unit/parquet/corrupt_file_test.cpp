// The reader on damaged files and on valid Parquet outside our subset: every case must give
// a specific error and never crash (truncation at every length, every byte flipped,
// bad magic, bad footer length, other types, codecs, encodings, optional fields), for
// float and int64 list columns alike.
#include <gtest/gtest.h>

#include <string>

#include "services/parquet/format.hpp"
#include "services/parquet/reader.hpp"
#include "tests/unit/parquet/parquet_test_files.hpp"

namespace egomi::parquet {
namespace {

using Bytes = std::vector<uint8_t>;

// A small valid file: 2 row groups, uncompressed or zstd, float list columns and scalars
// (LeRobot-like), or an int64 list column with float list and scalars (int64_lists).
Bytes small_file(Compression compression, bool int64_lists = false) {
  test_files::TempDir dir;
  WriterOptions options;
  options.compression = compression;
  options.row_group_rows = 3;
  options.page_values = 4;
  const std::string path = dir.file("small.parquet");
  const test_files::Table table = int64_lists ? test_files::int64_list_table(5, 2, 1)
                                              : test_files::lerobot_table(5, 2, true, 1);
  EXPECT_TRUE(test_files::write_table(path, table, options));
  return test_files::read_bytes(path);
}

std::string read_error(const Bytes& bytes) {
  std::string error;
  const auto file = read_parquet_bytes(bytes, "test.parquet", &error);
  if (file) return "";
  EXPECT_EQ(error.rfind("parquet file 'test.parquet': ", 0), 0u) << error;
  return error;
}

TEST(ParquetCorrupt, TheSmallFileIsValid) {
  for (Compression c : {Compression::kNone, Compression::kZstd}) {
    EXPECT_EQ(read_error(small_file(c)), "");
    EXPECT_EQ(read_error(small_file(c, true)), "");
  }
}

TEST(ParquetCorrupt, EveryTruncationIsRejected) {
  for (const Bytes& file :
       {small_file(Compression::kNone), small_file(Compression::kZstd),
        small_file(Compression::kNone, true), small_file(Compression::kZstd, true)}) {
    for (std::size_t n = 0; n < file.size(); ++n) {
      const Bytes cut(file.begin(), file.begin() + static_cast<std::ptrdiff_t>(n));
      EXPECT_NE(read_error(cut), "") << "truncated to " << n << " of " << file.size();
    }
  }
}

TEST(ParquetCorrupt, EveryFlippedByteIsSafe) {
  // A flipped value byte may still be a valid file; anything else must be an error. The
  // point is that no flip crashes, hangs or allocates wildly (run under ASan in CI).
  for (const Bytes& file :
       {small_file(Compression::kNone), small_file(Compression::kZstd),
        small_file(Compression::kNone, true), small_file(Compression::kZstd, true)}) {
    int rejected = 0;
    for (std::size_t i = 0; i < file.size(); ++i) {
      Bytes bad = file;
      bad[i] ^= 0xFF;
      rejected += read_error(bad).empty() ? 0 : 1;
    }
    EXPECT_GT(rejected, 0);
  }
}

TEST(ParquetCorrupt, MagicAndFooterLength) {
  const Bytes file = small_file(Compression::kZstd);
  Bytes bad = file;
  bad[0] = 'X';
  EXPECT_NE(read_error(bad).find("does not start with the magic PAR1"), std::string::npos);
  bad = file;
  bad.back() = 'X';
  EXPECT_NE(read_error(bad).find("does not end with the magic PAR1"), std::string::npos);
  bad = file;
  bad[bad.size() - 5] ^= 0x80;  // footer length's top byte: far beyond the file
  EXPECT_NE(read_error(bad).find("exceeds the file"), std::string::npos) << read_error(bad);
  bad = file;
  bad[bad.size() - 8] ^= 0x01;  // off by one: the footer no longer parses cleanly
  EXPECT_NE(read_error(bad), "");
  EXPECT_NE(read_error(Bytes{'P', 'A', 'R', '1'}).find("too short"), std::string::npos);
  bad = file;
  std::copy_n("PARE", 4, bad.end() - 4);
  EXPECT_NE(read_error(bad).find("encrypted"), std::string::npos);
}

TEST(ParquetCorrupt, FilesOutsideTheSubsetAreRejectedByName) {
  const Bytes file = small_file(Compression::kNone);
  struct Case {
    const char* expect;
    std::function<void(format::FileMetaData&)> edit;
  };
  const std::vector<Case> cases{
      {"compression codec 1", [](auto& m) { m.row_groups[0].columns[0].meta_data->codec = 1; }},
      {"only required", [](auto& m) { m.schema[7].repetition_type = format::kOptional; }},
      {"physical type 5", [](auto& m) { m.schema[8].type = 5; }},
      {"logical or converted", [](auto& m) { m.schema[9].converted_type = 18; }},
      {"only lists of required FLOAT or INT64 elements", [](auto& m) { m.schema[3].type = 5; }},
      {"chunk type disagrees", [](auto& m) { m.schema[3].type = format::kTypeInt64; }},
      {"dictionary",
       [](auto& m) { m.row_groups[0].columns[1].meta_data->dictionary_page_offset = 4; }},
      {"encoding 8", [](auto& m) { m.row_groups[0].columns[0].meta_data->encodings.push_back(8); }},
      {"another file", [](auto& m) { m.row_groups[0].columns[0].file_path = "other.parquet"; }},
      {"path_in_schema",
       [](auto& m) { m.row_groups[0].columns[0].meta_data->path_in_schema = {"x"}; }},
      {"rows, the row group", [](auto& m) { m.row_groups[0].num_rows = 4; }},
      {"the footer says", [](auto& m) { m.num_rows = 6; }},
      {"metadata says", [](auto& m) { m.row_groups[1].columns[6].meta_data->num_values = 3; }},
      {"outside the file's data",
       [](auto& m) { m.row_groups[0].columns[2].meta_data->total_compressed_size = 1 << 30; }},
      {"unknown format version", [](auto& m) { m.version = 3; }},
      {"columns, the schema", [](auto& m) { m.row_groups[0].columns.pop_back(); }},
  };
  for (const Case& c : cases) {
    const std::string error = read_error(test_files::rewrite_footer(file, c.edit));
    EXPECT_NE(error.find(c.expect), std::string::npos)
        << "expected '" << c.expect << "', got: " << error;
  }
}

TEST(ParquetCorrupt, Int64ListFilesOutsideTheSubsetAreRejectedByName) {
  // Schema: root, sparks.keyframes (LIST) > list > element, observation.state (LIST) > list
  // > element, timestamp, index.
  const Bytes file = small_file(Compression::kNone, true);
  struct Case {
    const char* expect;
    std::function<void(format::FileMetaData&)> edit;
  };
  const std::vector<Case> cases{
      {"only lists of required FLOAT or INT64 elements",
       [](auto& m) { m.schema[3].repetition_type = format::kOptional; }},
      {"chunk type disagrees", [](auto& m) { m.schema[3].type = format::kTypeFloat; }},
      {"chunk type disagrees",
       [](auto& m) { m.row_groups[0].columns[0].meta_data->type = format::kTypeFloat; }},
      {"metadata says", [](auto& m) { m.row_groups[1].columns[0].meta_data->num_values = 3; }},
      {"path_in_schema",
       [](auto& m) {
         m.row_groups[0].columns[0].meta_data->path_in_schema = {"sparks.keyframes"};
       }},
  };
  for (const Case& c : cases) {
    const std::string error = read_error(test_files::rewrite_footer(file, c.edit));
    EXPECT_NE(error.find(c.expect), std::string::npos)
        << "expected '" << c.expect << "', got: " << error;
  }
}

TEST(ParquetCorrupt, MissingFileGivesErrnoText) {
  std::string error;
  EXPECT_FALSE(read_parquet_file("/nonexistent/egomi.parquet", &error));
  EXPECT_NE(error.find("No such file or directory"), std::string::npos) << error;
}

}  // namespace
}  // namespace egomi::parquet
