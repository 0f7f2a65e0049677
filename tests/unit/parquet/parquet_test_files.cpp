// Helpers of the parquet tests (see parquet_test_files.hpp).
#include "tests/unit/parquet/parquet_test_files.hpp"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <bit>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <stdexcept>

namespace egomi::parquet::test_files {

std::vector<uint8_t> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return {};
  std::vector<uint8_t> bytes(static_cast<std::size_t>(in.tellg()));
  in.seekg(0);
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  return bytes;
}

void write_bytes(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

Table lerobot_table(int64_t rows, int list_size, bool specials, uint32_t seed) {
  Table t;
  t.rows = rows;
  t.schema = {{"observation.state", ColumnType::kFloat32List, list_size},
              {"action", ColumnType::kFloat32List, list_size},
              {"timestamp", ColumnType::kFloat32, 0},
              {"frame_index", ColumnType::kInt64, 0},
              {"episode_index", ColumnType::kInt64, 0},
              {"index", ColumnType::kInt64, 0},
              {"task_index", ColumnType::kInt64, 0}};
  for (const auto& s : t.schema) t.columns.push_back({s, {}, {}});
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> uniform(-3.0f, 3.0f);
  const std::vector<float> odd{std::numeric_limits<float>::quiet_NaN(),
                               std::numeric_limits<float>::infinity(),
                               -std::numeric_limits<float>::infinity(),
                               -0.0f,
                               0.0f,
                               std::numeric_limits<float>::denorm_min(),
                               -std::numeric_limits<float>::denorm_min(),
                               std::numeric_limits<float>::max(),
                               std::numeric_limits<float>::lowest(),
                               std::numeric_limits<float>::min()};
  auto value = [&](int64_t k) {
    if (specials && k % 7 == 3) return odd[static_cast<std::size_t>(k / 7) % odd.size()];
    return uniform(rng);
  };
  int64_t k = 0;
  for (int64_t r = 0; r < rows; ++r) {
    for (int i = 0; i < list_size; ++i) t.columns[0].floats.push_back(value(k++));
    for (int i = 0; i < list_size; ++i) t.columns[1].floats.push_back(value(k++));
    t.columns[2].floats.push_back(static_cast<float>(r) / 30.0f);
    t.columns[3].ints.push_back(r);
    t.columns[4].ints.push_back(specials && r == 0 ? std::numeric_limits<int64_t>::min() : 7);
    t.columns[5].ints.push_back(specials && r == 1 ? std::numeric_limits<int64_t>::max()
                                                   : 1000 + r);
    t.columns[6].ints.push_back(-static_cast<int64_t>(r % 3));
  }
  return t;
}

Table int64_list_table(int64_t rows, int list_size, uint32_t seed) {
  Table t;
  t.rows = rows;
  t.schema = {{"sparks.keyframes", ColumnType::kInt64List, list_size},
              {"observation.state", ColumnType::kFloat32List, 3},
              {"timestamp", ColumnType::kFloat32, 0},
              {"index", ColumnType::kInt64, 0}};
  for (const auto& s : t.schema) t.columns.push_back({s, {}, {}});
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> uniform(-3.0f, 3.0f);
  const int64_t beyond_double = (int64_t{1} << 53) + 1;
  const std::vector<int64_t> odd{std::numeric_limits<int64_t>::min(),
                                 std::numeric_limits<int64_t>::max(),
                                 0,
                                 -1,
                                 beyond_double,
                                 -beyond_double,
                                 std::numeric_limits<int64_t>::min() + 1,
                                 std::numeric_limits<int64_t>::max() - 1};
  int64_t k = 0;
  for (int64_t r = 0; r < rows; ++r) {
    for (int i = 0; i < list_size; ++i, ++k) {
      t.columns[0].ints.push_back(k % 5 == 2 ? odd[static_cast<std::size_t>(k / 5) % odd.size()]
                                             : static_cast<int64_t>(rng()));
    }
    for (int i = 0; i < 3; ++i) t.columns[1].floats.push_back(uniform(rng));
    t.columns[2].floats.push_back(static_cast<float>(r) / 30.0f);
    t.columns[3].ints.push_back(r);
  }
  return t;
}

bool write_table(const std::string& path, const Table& table, const WriterOptions& options,
                 bool row_api) {
  std::string error;
  auto writer = Writer::open(path, table.schema, options, &error);
  if (!writer) {
    ADD_FAILURE() << error;
    return false;
  }
  if (row_api) {
    std::vector<Cell> row(table.schema.size());
    for (int64_t r = 0; r < table.rows; ++r) {
      for (std::size_t c = 0; c < table.schema.size(); ++c) {
        const ColumnSpec& s = table.schema[c];
        const ColumnData& d = table.columns[c];
        if (s.type == ColumnType::kFloat32) {
          row[c] = d.floats[static_cast<std::size_t>(r)];
        } else if (s.type == ColumnType::kInt64) {
          row[c] = d.ints[static_cast<std::size_t>(r)];
        } else if (s.type == ColumnType::kInt64List) {
          row[c] = std::span<const int64_t>(d.ints).subspan(
              static_cast<std::size_t>(r * s.list_size), static_cast<std::size_t>(s.list_size));
        } else {
          row[c] = std::span<const float>(d.floats).subspan(
              static_cast<std::size_t>(r * s.list_size), static_cast<std::size_t>(s.list_size));
        }
      }
      if (!writer->append_row(row)) {
        ADD_FAILURE() << writer->error();
        return false;
      }
    }
  } else {
    std::vector<ColumnValues> columns;
    for (const ColumnData& d : table.columns) {
      if (is_int64(d.spec.type)) {
        columns.emplace_back(std::span<const int64_t>(d.ints));
      } else {
        columns.emplace_back(std::span<const float>(d.floats));
      }
    }
    if (!writer->append_columns(table.rows, columns)) {
      ADD_FAILURE() << writer->error();
      return false;
    }
  }
  if (!writer->close()) {
    ADD_FAILURE() << writer->error();
    return false;
  }
  return true;
}

::testing::AssertionResult same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size()) {
    return ::testing::AssertionFailure() << "sizes " << a.size() << " and " << b.size();
  }
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::bit_cast<uint32_t>(a[i]) != std::bit_cast<uint32_t>(b[i])) {
      return ::testing::AssertionFailure()
             << "value " << i << ": bits " << std::hex << std::bit_cast<uint32_t>(a[i]) << " and "
             << std::bit_cast<uint32_t>(b[i]);
    }
  }
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult same_table(const ParquetFile& file, const Table& table) {
  if (file.num_rows != table.rows) {
    return ::testing::AssertionFailure() << "rows " << file.num_rows << " vs " << table.rows;
  }
  if (file.columns.size() != table.columns.size()) {
    return ::testing::AssertionFailure() << "column counts differ";
  }
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    ColumnSpec want = table.schema[c];
    if (table.rows == 0) want.list_size = 0;  // not recoverable from an empty file
    if (!(file.columns[c].spec == want)) {
      return ::testing::AssertionFailure()
             << "column " << c << " spec differs: '" << file.columns[c].spec.name << "' list_size "
             << file.columns[c].spec.list_size;
    }
    if (file.columns[c].ints != table.columns[c].ints) {
      return ::testing::AssertionFailure() << "column " << c << " int64 values differ";
    }
    auto floats = same_bits(file.columns[c].floats, table.columns[c].floats);
    if (!floats) return floats << " in column " << c;
  }
  return ::testing::AssertionSuccess();
}

format::FileMetaData footer_of(const std::vector<uint8_t>& file) {
  const std::size_t n = file.size();
  const uint32_t length =
      static_cast<uint32_t>(file[n - 8]) | static_cast<uint32_t>(file[n - 7]) << 8 |
      static_cast<uint32_t>(file[n - 6]) << 16 | static_cast<uint32_t>(file[n - 5]) << 24;
  return format::decode_file_metadata(std::span(file).subspan(n - 8 - length, length));
}

std::vector<uint8_t> rewrite_footer(const std::vector<uint8_t>& file,
                                    const std::function<void(format::FileMetaData&)>& edit) {
  const std::size_t n = file.size();
  const uint32_t length =
      static_cast<uint32_t>(file[n - 8]) | static_cast<uint32_t>(file[n - 7]) << 8 |
      static_cast<uint32_t>(file[n - 6]) << 16 | static_cast<uint32_t>(file[n - 5]) << 24;
  format::FileMetaData m = footer_of(file);
  edit(m);
  std::vector<uint8_t> out(file.begin(),
                           file.begin() + static_cast<std::ptrdiff_t>(n - 8 - length));
  const std::vector<uint8_t> footer = format::encode_file_metadata(m);
  out.insert(out.end(), footer.begin(), footer.end());
  const auto size = static_cast<uint32_t>(footer.size());
  for (int b = 0; b < 4; ++b) out.push_back(static_cast<uint8_t>(size >> (8 * b)));
  out.insert(out.end(), {'P', 'A', 'R', '1'});
  return out;
}

}  // namespace egomi::parquet::test_files
