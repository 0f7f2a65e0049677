// Writer + reader: a tiny file checked structurally (magic, footer length, schema elements,
// statistics), round trips through both append APIs, row groups and pages, int64 list
// columns (layout, statistics, extremes, 0/1/many rows), and the writer's rejections of bad
// schemas, options and rows.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>

#include "services/parquet/format.hpp"
#include "services/parquet/reader.hpp"
#include "services/parquet/writer.hpp"
#include "tests/unit/parquet/parquet_test_files.hpp"

namespace egomi::parquet {
namespace {

using test_files::TempDir;

float f32(const std::string& bytes) {
  float v = 0;
  EXPECT_EQ(bytes.size(), 4u);
  std::memcpy(&v, bytes.data(), 4);
  return v;
}

int64_t i64(const std::string& bytes) {
  int64_t v = 0;
  EXPECT_EQ(bytes.size(), 8u);
  std::memcpy(&v, bytes.data(), 8);
  return v;
}

TEST(ParquetFile, TinyFileStructure) {
  TempDir dir;
  const std::string path = dir.file("tiny.parquet");
  WriterOptions options;
  options.compression = Compression::kNone;
  options.key_value_metadata = {{"huggingface", R"({"info": {"features": {}}})"}};
  std::string error;
  auto w = Writer::open(path,
                        {{"x", ColumnType::kFloat32, 0},
                         {"n", ColumnType::kInt64, 0},
                         {"observation.state", ColumnType::kFloat32List, 2}},
                        options, &error);
  ASSERT_TRUE(w) << error;
  const float l0[2] = {1.0f, -2.0f};
  const float l1[2] = {0.5f, 0.0f};
  const float l2[2] = {-0.0f, 8.0f};
  ASSERT_TRUE(w->append_row(std::vector<Cell>{1.5f, int64_t{-3}, std::span<const float>(l0)}));
  ASSERT_TRUE(w->append_row(std::vector<Cell>{-0.0f, int64_t{10}, std::span<const float>(l1)}));
  ASSERT_TRUE(w->append_row(std::vector<Cell>{0.0f, int64_t{4}, std::span<const float>(l2)}));
  ASSERT_TRUE(w->close()) << w->error();

  const std::vector<uint8_t> bytes = test_files::read_bytes(path);
  ASSERT_GT(bytes.size(), 12u);
  EXPECT_EQ(std::memcmp(bytes.data(), "PAR1", 4), 0);
  EXPECT_EQ(std::memcmp(bytes.data() + bytes.size() - 4, "PAR1", 4), 0);
  uint32_t footer_length = 0;
  std::memcpy(&footer_length, bytes.data() + bytes.size() - 8, 4);
  ASSERT_LT(footer_length, bytes.size() - 12);

  const format::FileMetaData m = test_files::footer_of(bytes);
  EXPECT_EQ(m.version, 1);
  EXPECT_EQ(m.num_rows, 3);
  EXPECT_EQ(m.created_by, created_by());
  EXPECT_EQ(created_by().rfind("egomi parquet writer version ", 0), 0u);
  ASSERT_EQ(m.key_value_metadata.size(), 1u);
  EXPECT_EQ(m.key_value_metadata[0].first, "huggingface");
  EXPECT_EQ(m.column_orders_type_order, 3);

  // root, x, n, observation.state (LIST) > list (repeated) > element (required float)
  ASSERT_EQ(m.schema.size(), 6u);
  EXPECT_EQ(m.schema[0].num_children, 3);
  EXPECT_EQ(m.schema[1].type, format::kTypeFloat);
  EXPECT_EQ(m.schema[1].repetition_type, format::kRequired);
  EXPECT_EQ(m.schema[2].type, format::kTypeInt64);
  EXPECT_EQ(m.schema[3].name, "observation.state");
  EXPECT_FALSE(m.schema[3].type);
  EXPECT_EQ(m.schema[3].repetition_type, format::kRequired);
  EXPECT_EQ(m.schema[3].converted_type, format::kConvertedList);
  EXPECT_EQ(m.schema[3].logical_type, format::kLogicalList);
  EXPECT_EQ(m.schema[4].name, "list");
  EXPECT_EQ(m.schema[4].repetition_type, format::kRepeated);
  EXPECT_EQ(m.schema[5].name, "element");
  EXPECT_EQ(m.schema[5].type, format::kTypeFloat);
  EXPECT_EQ(m.schema[5].repetition_type, format::kRequired);

  ASSERT_EQ(m.row_groups.size(), 1u);
  const format::RowGroup& g = m.row_groups[0];
  EXPECT_EQ(g.num_rows, 3);
  ASSERT_EQ(g.columns.size(), 3u);
  EXPECT_EQ(g.file_offset, 4);
  const format::ColumnMetaData& x = *g.columns[0].meta_data;
  EXPECT_EQ(x.data_page_offset, 4);
  EXPECT_EQ(x.codec, format::kCodecUncompressed);
  EXPECT_EQ(x.num_values, 3);
  // Uncompressed: compressed and uncompressed sizes agree; 3 floats + a page header.
  EXPECT_EQ(x.total_compressed_size, x.total_uncompressed_size);
  EXPECT_GT(x.total_compressed_size, 12);
  // Chunks are contiguous, in schema order, ending where the footer starts.
  const format::ColumnMetaData& n = *g.columns[1].meta_data;
  const format::ColumnMetaData& s = *g.columns[2].meta_data;
  EXPECT_EQ(n.data_page_offset, x.data_page_offset + x.total_compressed_size);
  EXPECT_EQ(s.data_page_offset, n.data_page_offset + n.total_compressed_size);
  EXPECT_EQ(static_cast<std::size_t>(s.data_page_offset + s.total_compressed_size),
            bytes.size() - 8 - footer_length);
  EXPECT_EQ(s.path_in_schema, (std::vector<std::string>{"observation.state", "list", "element"}));
  EXPECT_EQ(s.num_values, 6);

  // Statistics: zeros as -0.0 (min) and +0.0 (max); int64 exact.
  ASSERT_TRUE(x.statistics);
  EXPECT_EQ(x.statistics->null_count, 0);
  EXPECT_EQ(x.statistics->nan_count, 0);
  EXPECT_EQ(std::bit_cast<uint32_t>(f32(*x.statistics->min_value)), std::bit_cast<uint32_t>(-0.0f));
  EXPECT_EQ(f32(*x.statistics->max_value), 1.5f);
  EXPECT_EQ(i64(*n.statistics->min_value), -3);
  EXPECT_EQ(i64(*n.statistics->max_value), 10);
  EXPECT_EQ(f32(*s.statistics->min_value), -2.0f);
  EXPECT_EQ(f32(*s.statistics->max_value), 8.0f);

  const auto file = read_parquet_file(path, &error);
  ASSERT_TRUE(file) << error;
  EXPECT_EQ(file->num_rows, 3);
  EXPECT_EQ(file->row_groups, 1);
  EXPECT_EQ(file->data_pages, 3);
  EXPECT_EQ(file->compression, Compression::kNone);
  EXPECT_EQ(file->created_by, created_by());
  EXPECT_EQ(file->key_value_metadata, options.key_value_metadata);
  ASSERT_EQ(file->find("observation.state"), 2);
  EXPECT_EQ(file->columns[2].spec.list_size, 2);
  EXPECT_TRUE(test_files::same_bits(file->columns[0].floats, {1.5f, -0.0f, 0.0f}));
  EXPECT_EQ(file->columns[1].ints, (std::vector<int64_t>{-3, 10, 4}));
  EXPECT_TRUE(
      test_files::same_bits(file->columns[2].floats, {1.0f, -2.0f, 0.5f, 0.0f, -0.0f, 8.0f}));
}

TEST(ParquetFile, NanLeavesMinMaxOut) {
  TempDir dir;
  const std::string path = dir.file("nan.parquet");
  std::string error;
  auto w = Writer::open(path, {{"x", ColumnType::kFloat32, 0}}, {}, &error);
  ASSERT_TRUE(w) << error;
  for (float v : {1.0f, std::numeric_limits<float>::quiet_NaN(), -4.0f}) {
    ASSERT_TRUE(w->append_row(std::vector<Cell>{v}));
  }
  ASSERT_TRUE(w->close());
  const auto m = test_files::footer_of(test_files::read_bytes(path));
  const auto& stats = *m.row_groups[0].columns[0].meta_data->statistics;
  EXPECT_EQ(stats.nan_count, 1);
  EXPECT_EQ(stats.null_count, 0);
  EXPECT_FALSE(stats.min_value);
  EXPECT_FALSE(stats.max_value);
}

TEST(ParquetFile, RowGroupsPagesAndBothAppendApisGiveTheSameFile) {
  TempDir dir;
  const test_files::Table table = test_files::lerobot_table(1000, 29, true, 7);
  for (Compression compression : {Compression::kNone, Compression::kZstd}) {
    WriterOptions options;
    options.compression = compression;
    options.row_group_rows = 300;  // 300, 300, 300, 100
    options.page_values = 100;     // 3 rows per list page, 100 per scalar page
    const std::string by_row = dir.file("rows.parquet");
    const std::string by_column = dir.file("columns.parquet");
    ASSERT_TRUE(test_files::write_table(by_row, table, options, true));
    ASSERT_TRUE(test_files::write_table(by_column, table, options, false));
    EXPECT_EQ(test_files::read_bytes(by_row), test_files::read_bytes(by_column));

    std::string error;
    const auto file = read_parquet_file(by_row, &error);
    ASSERT_TRUE(file) << error;
    EXPECT_TRUE(test_files::same_table(*file, table));
    EXPECT_EQ(file->row_groups, 4);
    EXPECT_EQ(file->compression, compression);
    // Per group of 300 rows: 2 list columns x 100 pages + 5 scalars x 3 pages; the last
    // group of 100 rows: 2 x 34 + 5 x 1.
    EXPECT_EQ(file->data_pages, 3 * (2 * 100 + 5 * 3) + (2 * 34 + 5 * 1));
    const auto m = test_files::footer_of(test_files::read_bytes(by_row));
    EXPECT_EQ(m.row_groups[3].num_rows, 100);
    EXPECT_EQ(m.row_groups[2].ordinal, 2);
  }
}

TEST(ParquetFile, BatchesSplitAcrossRowGroups) {
  TempDir dir;
  const test_files::Table table = test_files::lerobot_table(250, 3, false, 11);
  WriterOptions options;
  options.row_group_rows = 64;
  std::string error;
  auto w = Writer::open(dir.file("b.parquet"), table.schema, options, &error);
  ASSERT_TRUE(w) << error;
  // Batches of 100, 100 and 50 rows.
  for (int64_t start = 0; start < 250; start += 100) {
    const int64_t n = std::min<int64_t>(100, 250 - start);
    std::vector<ColumnValues> columns;
    for (const auto& d : table.columns) {
      const auto per_row =
          static_cast<std::size_t>(d.spec.type == ColumnType::kFloat32List ? 3 : 1);
      const auto from = static_cast<std::size_t>(start) * per_row;
      const auto count = static_cast<std::size_t>(n) * per_row;
      if (d.spec.type == ColumnType::kInt64) {
        columns.emplace_back(std::span<const int64_t>(d.ints).subspan(from, count));
      } else {
        columns.emplace_back(std::span<const float>(d.floats).subspan(from, count));
      }
    }
    ASSERT_TRUE(w->append_columns(n, columns)) << w->error();
  }
  EXPECT_EQ(w->rows(), 250);
  ASSERT_TRUE(w->close()) << w->error();
  const auto file = read_parquet_file(dir.file("b.parquet"), &error);
  ASSERT_TRUE(file) << error;
  EXPECT_EQ(file->row_groups, 4);  // 64, 64, 64, 58
  EXPECT_TRUE(test_files::same_table(*file, table));
}

TEST(ParquetFile, ZeroRowsAndOneRow) {
  TempDir dir;
  for (int64_t rows : {0, 1}) {
    const test_files::Table table = test_files::lerobot_table(rows, 29, false, 3);
    const std::string path = dir.file(std::to_string(rows) + "_rows.parquet");
    ASSERT_TRUE(test_files::write_table(path, table, {}));
    std::string error;
    const auto file = read_parquet_file(path, &error);
    ASSERT_TRUE(file) << error;
    EXPECT_EQ(file->row_groups, rows);
    EXPECT_TRUE(test_files::same_table(*file, table));
  }
}

TEST(ParquetInt64List, TinyFileStructureAndStatistics) {
  TempDir dir;
  const std::string path = dir.file("ids.parquet");
  WriterOptions options;
  options.compression = Compression::kNone;
  std::string error;
  auto w = Writer::open(path, {{"sparks.keyframes", ColumnType::kInt64List, 3}}, options, &error);
  ASSERT_TRUE(w) << error;
  const int64_t lo = std::numeric_limits<int64_t>::min();
  const int64_t hi = std::numeric_limits<int64_t>::max();
  const int64_t r0[3] = {5, lo, -1};
  const int64_t r1[3] = {hi, 0, (int64_t{1} << 53) + 1};
  ASSERT_TRUE(w->append_row(std::vector<Cell>{std::span<const int64_t>(r0)})) << w->error();
  ASSERT_TRUE(w->append_row(std::vector<Cell>{std::span<const int64_t>(r1)})) << w->error();
  ASSERT_TRUE(w->close()) << w->error();

  const format::FileMetaData m = test_files::footer_of(test_files::read_bytes(path));
  // root, sparks.keyframes (LIST) > list (repeated) > element (required int64)
  ASSERT_EQ(m.schema.size(), 4u);
  EXPECT_EQ(m.schema[1].name, "sparks.keyframes");
  EXPECT_FALSE(m.schema[1].type);
  EXPECT_EQ(m.schema[1].repetition_type, format::kRequired);
  EXPECT_EQ(m.schema[1].converted_type, format::kConvertedList);
  EXPECT_EQ(m.schema[1].logical_type, format::kLogicalList);
  EXPECT_EQ(m.schema[2].name, "list");
  EXPECT_EQ(m.schema[2].repetition_type, format::kRepeated);
  EXPECT_FALSE(m.schema[2].type);
  EXPECT_EQ(m.schema[3].name, "element");
  EXPECT_EQ(m.schema[3].type, format::kTypeInt64);
  EXPECT_EQ(m.schema[3].repetition_type, format::kRequired);
  EXPECT_EQ(m.column_orders_type_order, 1);

  ASSERT_EQ(m.row_groups.size(), 1u);
  const format::ColumnMetaData& c = *m.row_groups[0].columns[0].meta_data;
  EXPECT_EQ(c.type, format::kTypeInt64);
  EXPECT_EQ(c.path_in_schema, (std::vector<std::string>{"sparks.keyframes", "list", "element"}));
  EXPECT_EQ(c.num_values, 6);
  EXPECT_EQ(c.encodings, (std::vector<int32_t>{format::kEncodingPlain, format::kEncodingRle}));
  ASSERT_TRUE(c.statistics);
  EXPECT_EQ(c.statistics->null_count, 0);
  EXPECT_FALSE(c.statistics->nan_count);
  EXPECT_EQ(i64(*c.statistics->min_value), lo);
  EXPECT_EQ(i64(*c.statistics->max_value), hi);
  // One page: header, then both level runs (4-byte length + RLE/bit-packed, 6 levels each)
  // and the 6 PLAIN int64 values, 48 bytes, little-endian, at the end of the chunk.
  const std::vector<uint8_t> bytes = test_files::read_bytes(path);
  const auto chunk_end = static_cast<std::size_t>(c.data_page_offset + c.total_compressed_size);
  int64_t last = 0;
  std::memcpy(&last, bytes.data() + chunk_end - 8, 8);
  EXPECT_EQ(last, (int64_t{1} << 53) + 1);
  int64_t first = 0;
  std::memcpy(&first, bytes.data() + chunk_end - 48, 8);
  EXPECT_EQ(first, 5);

  const auto file = read_parquet_file(path, &error);
  ASSERT_TRUE(file) << error;
  ASSERT_EQ(file->columns.size(), 1u);
  EXPECT_EQ(file->columns[0].spec, (ColumnSpec{"sparks.keyframes", ColumnType::kInt64List, 3}));
  EXPECT_EQ(file->columns[0].ints,
            (std::vector<int64_t>{5, lo, -1, hi, 0, (int64_t{1} << 53) + 1}));
  EXPECT_TRUE(file->columns[0].floats.empty());
  EXPECT_EQ(file->data_pages, 1);
}

TEST(ParquetInt64List, RowGroupsPagesAndBothAppendApisGiveTheSameFile) {
  TempDir dir;
  const test_files::Table table = test_files::int64_list_table(1000, 16, 9);
  for (Compression compression : {Compression::kNone, Compression::kZstd}) {
    WriterOptions options;
    options.compression = compression;
    options.row_group_rows = 300;  // 300, 300, 300, 100
    options.page_values = 50;      // 3 rows per int64 list page, 16 per float list page
    const std::string by_row = dir.file("rows.parquet");
    const std::string by_column = dir.file("columns.parquet");
    ASSERT_TRUE(test_files::write_table(by_row, table, options, true));
    ASSERT_TRUE(test_files::write_table(by_column, table, options, false));
    EXPECT_EQ(test_files::read_bytes(by_row), test_files::read_bytes(by_column));

    std::string error;
    const auto file = read_parquet_file(by_row, &error);
    ASSERT_TRUE(file) << error;
    EXPECT_TRUE(test_files::same_table(*file, table));
    EXPECT_EQ(file->row_groups, 4);
    EXPECT_EQ(file->compression, compression);
    // Per group of 300 rows: int64 list 100 pages, float list 19, two scalars 6 each; the
    // last group of 100 rows: 34, 7, 2 and 2.
    EXPECT_EQ(file->data_pages, 3 * (100 + 19 + 6 + 6) + (34 + 7 + 2 + 2));
    // Chunk statistics: min and max over each row group's list values.
    const auto m = test_files::footer_of(test_files::read_bytes(by_row));
    ASSERT_EQ(m.row_groups.size(), 4u);
    for (std::size_t g = 0; g < m.row_groups.size(); ++g) {
      const auto begin = table.columns[0].ints.begin() + static_cast<std::ptrdiff_t>(g * 300 * 16);
      const auto end =
          begin + static_cast<std::ptrdiff_t>(std::min<std::size_t>(300, 1000 - g * 300) * 16);
      const auto [lo, hi] = std::minmax_element(begin, end);
      const format::ColumnMetaData& c = *m.row_groups[g].columns[0].meta_data;
      EXPECT_EQ(c.num_values, (end - begin));
      ASSERT_TRUE(c.statistics);
      EXPECT_EQ(i64(*c.statistics->min_value), *lo) << "row group " << g;
      EXPECT_EQ(i64(*c.statistics->max_value), *hi) << "row group " << g;
    }
    // The extremes are among the values, so the first group's statistics are the extremes.
    EXPECT_EQ(i64(*m.row_groups[0].columns[0].meta_data->statistics->min_value),
              std::numeric_limits<int64_t>::min());
    EXPECT_EQ(i64(*m.row_groups[0].columns[0].meta_data->statistics->max_value),
              std::numeric_limits<int64_t>::max());
  }
}

TEST(ParquetInt64List, ZeroOneAndManyRows) {
  TempDir dir;
  struct Shape {
    int64_t rows;
    int list_size;
  };
  for (const Shape shape : {Shape{0, 7}, Shape{1, 7}, Shape{1, 1}, Shape{10, 1}, Shape{2000, 29}}) {
    const test_files::Table table = test_files::int64_list_table(shape.rows, shape.list_size, 5);
    for (bool row_api : {true, false}) {
      const std::string path = dir.file("rows.parquet");
      WriterOptions options;
      options.row_group_rows = 700;
      ASSERT_TRUE(test_files::write_table(path, table, options, row_api));
      std::string error;
      const auto file = read_parquet_file(path, &error);
      ASSERT_TRUE(file) << error;
      EXPECT_EQ(file->row_groups, (shape.rows + 699) / 700);
      EXPECT_TRUE(test_files::same_table(*file, table))
          << shape.rows << " rows of " << shape.list_size;
      EXPECT_EQ(file->columns[0].spec.type, ColumnType::kInt64List);
    }
  }
}

TEST(ParquetInt64List, RejectsWrongListsAndKeepsGoing) {
  TempDir dir;
  std::string error;
  EXPECT_FALSE(Writer::open(dir.file("x.parquet"), {{"k", ColumnType::kInt64List, 0}}, {}, &error));
  EXPECT_NE(error.find("column 0 'k': list_size must be in 1.."), std::string::npos) << error;

  auto w = Writer::open(dir.file("x.parquet"),
                        {{"k", ColumnType::kInt64List, 2}, {"s", ColumnType::kFloat32List, 2}}, {},
                        &error);
  ASSERT_TRUE(w) << error;
  const int64_t two[2] = {1, 2};
  const int64_t three[3] = {1, 2, 3};
  const float floats[2] = {1, 2};
  EXPECT_FALSE(w->append_row(
      std::vector<Cell>{std::span<const int64_t>(three), std::span<const float>(floats)}));
  EXPECT_NE(w->error().find("column 0 'k': a row holds 3 values, the column 2"), std::string::npos)
      << w->error();
  EXPECT_FALSE(w->append_row(
      std::vector<Cell>{std::span<const int64_t>(two, 1), std::span<const float>(floats)}));
  EXPECT_NE(w->error().find("a row holds 1 values, the column 2"), std::string::npos) << w->error();
  EXPECT_FALSE(w->append_row(
      std::vector<Cell>{std::span<const float>(floats), std::span<const float>(floats)}));
  EXPECT_NE(w->error().find("column 0 'k': the cell is not a int64 list"), std::string::npos)
      << w->error();
  EXPECT_FALSE(w->append_row(std::vector<Cell>{int64_t{1}, std::span<const float>(floats)}));
  EXPECT_NE(w->error().find("the cell is not a int64 list"), std::string::npos) << w->error();
  EXPECT_FALSE(w->append_row(
      std::vector<Cell>{std::span<const int64_t>(two), std::span<const int64_t>(two)}));
  EXPECT_NE(w->error().find("column 1 's': the cell is not a float32 list"), std::string::npos)
      << w->error();
  const std::vector<float> s4(4, 0.0f);
  EXPECT_FALSE(w->append_columns(
      2, std::vector<ColumnValues>{std::span<const int64_t>(three), std::span<const float>(s4)}));
  EXPECT_NE(w->error().find("column 0 'k': the batch holds 3 values, 2 rows need 4"),
            std::string::npos)
      << w->error();
  EXPECT_FALSE(w->append_columns(1, std::vector<ColumnValues>{std::span<const float>(floats),
                                                              std::span<const float>(floats)}));
  EXPECT_NE(w->error().find("column 0 'k': the batch is not of int64 list"), std::string::npos)
      << w->error();
  EXPECT_FALSE(w->failed());
  EXPECT_EQ(w->rows(), 0);
  ASSERT_TRUE(w->append_row(
      std::vector<Cell>{std::span<const int64_t>(two), std::span<const float>(floats)}));
  ASSERT_TRUE(w->close()) << w->error();
  const auto file = read_parquet_file(dir.file("x.parquet"), &error);
  ASSERT_TRUE(file) << error;
  EXPECT_EQ(file->num_rows, 1);
  EXPECT_EQ(file->columns[0].ints, (std::vector<int64_t>{1, 2}));
  EXPECT_TRUE(test_files::same_bits(file->columns[1].floats, {1.0f, 2.0f}));
}

TEST(ParquetSchema, ColumnTypeNames) {
  EXPECT_EQ(to_string(ColumnType::kFloat32), "float32");
  EXPECT_EQ(to_string(ColumnType::kInt64), "int64");
  EXPECT_EQ(to_string(ColumnType::kFloat32List), "float32 list");
  EXPECT_EQ(to_string(ColumnType::kInt64List), "int64 list");
  EXPECT_TRUE(is_list(ColumnType::kInt64List) && is_int64(ColumnType::kInt64List));
  EXPECT_TRUE(is_list(ColumnType::kFloat32List) && !is_int64(ColumnType::kFloat32List));
  EXPECT_TRUE(!is_list(ColumnType::kInt64) && is_int64(ColumnType::kInt64));
  EXPECT_TRUE(!is_list(ColumnType::kFloat32) && !is_int64(ColumnType::kFloat32));
}

TEST(ParquetWriter, RejectsBadSchemasAndOptions) {
  TempDir dir;
  const std::string path = dir.file("x.parquet");
  std::string error;
  EXPECT_FALSE(Writer::open(path, {}, {}, &error));
  EXPECT_NE(error.find("no columns"), std::string::npos) << error;
  EXPECT_FALSE(Writer::open(path, {{"", ColumnType::kFloat32, 0}}, {}, &error));
  EXPECT_NE(error.find("empty name"), std::string::npos) << error;
  EXPECT_FALSE(Writer::open(path, {{"a", ColumnType::kFloat32, 0}, {"a", ColumnType::kInt64, 0}},
                            {}, &error));
  EXPECT_NE(error.find("used twice"), std::string::npos) << error;
  EXPECT_FALSE(Writer::open(path, {{"action", ColumnType::kFloat32List, 0}}, {}, &error));
  EXPECT_NE(error.find("list_size must be in 1.."), std::string::npos) << error;
  EXPECT_FALSE(Writer::open(path, {{"a", ColumnType::kInt64, 3}}, {}, &error));
  EXPECT_NE(error.find("list_size must be 0"), std::string::npos) << error;
  WriterOptions options;
  options.row_group_rows = 0;
  EXPECT_FALSE(Writer::open(path, {{"a", ColumnType::kInt64, 0}}, options, &error));
  EXPECT_NE(error.find("row_group_rows"), std::string::npos) << error;
  options = {};
  options.page_values = 0;
  EXPECT_FALSE(Writer::open(path, {{"a", ColumnType::kInt64, 0}}, options, &error));
  EXPECT_NE(error.find("page_values"), std::string::npos) << error;
  options = {};
  options.zstd_level = 1000;
  EXPECT_FALSE(Writer::open(path, {{"a", ColumnType::kInt64, 0}}, options, &error));
  EXPECT_NE(error.find("zstd_level"), std::string::npos) << error;
  EXPECT_FALSE(
      Writer::open(dir.file("missing/x.parquet"), {{"a", ColumnType::kInt64, 0}}, {}, &error));
  EXPECT_NE(error.find("No such file or directory"), std::string::npos) << error;
}

TEST(ParquetWriter, RejectsBadRowsAndKeepsGoing) {
  TempDir dir;
  std::string error;
  auto w = Writer::open(dir.file("x.parquet"),
                        {{"t", ColumnType::kFloat32, 0}, {"s", ColumnType::kFloat32List, 2}}, {},
                        &error);
  ASSERT_TRUE(w) << error;
  const float two[2] = {1, 2};
  const float three[3] = {1, 2, 3};
  EXPECT_FALSE(w->append_row(std::vector<Cell>{1.0f}));
  EXPECT_NE(w->error().find("1 cells"), std::string::npos) << w->error();
  EXPECT_FALSE(w->append_row(std::vector<Cell>{int64_t{1}, std::span<const float>(two)}));
  EXPECT_NE(w->error().find("column 0 't'"), std::string::npos) << w->error();
  EXPECT_FALSE(w->append_row(std::vector<Cell>{1.0f, std::span<const float>(three)}));
  EXPECT_NE(w->error().find("holds 3 values, the column 2"), std::string::npos) << w->error();
  const std::vector<float> t(3, 0.0f);
  EXPECT_FALSE(w->append_columns(
      2, std::vector<ColumnValues>{std::span<const float>(t), std::span<const float>(three)}));
  EXPECT_NE(w->error().find("batch holds 3 values"), std::string::npos) << w->error();
  EXPECT_FALSE(w->failed());
  EXPECT_EQ(w->rows(), 0);
  ASSERT_TRUE(w->append_row(std::vector<Cell>{1.0f, std::span<const float>(two)}));
  ASSERT_TRUE(w->close()) << w->error();
  EXPECT_FALSE(w->append_row(std::vector<Cell>{1.0f, std::span<const float>(two)}));
  EXPECT_NE(w->error().find("closed"), std::string::npos) << w->error();
  const auto file = read_parquet_file(dir.file("x.parquet"), &error);
  ASSERT_TRUE(file) << error;
  EXPECT_EQ(file->num_rows, 1);
}

TEST(ParquetWriter, ReportsWriteErrorsWithErrnoText) {
  // /dev/full accepts open(2) and fails every write(2) with ENOSPC.
  std::string error;
  auto w = Writer::open("/dev/full", {{"a", ColumnType::kInt64, 0}}, {}, &error);
  ASSERT_FALSE(w);
  EXPECT_NE(error.find("write '/dev/full': No space left on device"), std::string::npos) << error;
}

}  // namespace
}  // namespace egomi::parquet
