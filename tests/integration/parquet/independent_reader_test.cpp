// Files written by egomi_parquet, read by independent readers: DuckDB (through
// tests/readers/parquet_dump.mjs) and, when importable, pyarrow. Checks the schema DuckDB
// infers (FLOAT, BIGINT, FLOAT[], BIGINT[]), every value bit for bit (int64 list values
// exactly, extremes and values beyond 2^53 included), key/value metadata, row groups, codecs
// and statistics, for several row groups and pages, zstd and none, NaN/±inf/-0.0, 0, 1 and
// 100k rows, and SQL over dotted list columns. Skips (with the reason) when node_modules or
// pyarrow is absent.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "services/parquet/reader.hpp"
#include "services/parquet/writer.hpp"
#include "tests/unit/parquet/parquet_test_files.hpp"

namespace egomi::parquet {
namespace {

using nlohmann::json;
namespace tf = test_files;

const std::string kSourceDir = EGOMI_SOURCE_DIR;

std::string hex32(float v) {
  char text[9];
  std::snprintf(text, sizeof text, "%08x", std::bit_cast<uint32_t>(v));
  return text;
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// Runs command with stdout to out_path, stderr to err_path; returns the exit status.
int run(const std::string& command, const std::string& out_path, const std::string& err_path) {
  const int status =
      std::system((command + " >" + shell_quote(out_path) + " 2>" + shell_quote(err_path)).c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A SQL string literal.
std::string sql_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

std::string slurp(const std::string& path) {
  const std::vector<uint8_t> bytes = tf::read_bytes(path);
  return {bytes.begin(), bytes.end()};
}

struct Case {
  std::string name;
  tf::Table table;
  WriterOptions options;
  int64_t row_groups = 0;
};

std::vector<Case> make_cases() {
  std::vector<Case> cases;
  const std::string hf =
      R"({"info": {"features": {"observation.state": {"feature": {"dtype": "float32", "_type": "Value"}, "length": 29, "_type": "Sequence"}}}})";
  {
    Case c{"episode_zstd.parquet", tf::lerobot_table(1000, 29, true, 1), {}, 4};
    c.options.row_group_rows = 300;
    c.options.page_values = 1000;
    c.options.key_value_metadata = {{"huggingface", hf}};
    cases.push_back(std::move(c));
  }
  {
    Case c{"episode_none.parquet", tf::lerobot_table(1000, 29, true, 2), {}, 8};
    c.options.compression = Compression::kNone;
    c.options.row_group_rows = 128;
    c.options.page_values = 64;  // two list rows per page
    c.options.key_value_metadata = {{"huggingface", hf}, {"egomi", "{}"}};
    cases.push_back(std::move(c));
  }
  cases.push_back({"empty.parquet", tf::lerobot_table(0, 29, false, 3), {}, 0});
  cases.push_back({"one_row.parquet", tf::lerobot_table(1, 29, true, 4), {}, 1});
  cases.push_back({"big.parquet", tf::lerobot_table(100000, 29, false, 5), {}, 1});
  {
    Case c{"int64_lists_zstd.parquet", tf::int64_list_table(1000, 16, 6), {}, 4};
    c.options.row_group_rows = 300;
    c.options.page_values = 50;  // three int64 list rows per page
    cases.push_back(std::move(c));
  }
  {
    Case c{"int64_lists_none.parquet", tf::int64_list_table(777, 29, 7), {}, 4};
    c.options.compression = Compression::kNone;
    c.options.row_group_rows = 200;
    c.options.page_values = 100;
    cases.push_back(std::move(c));
  }
  cases.push_back({"int64_lists_empty.parquet", tf::int64_list_table(0, 5, 8), {}, 0});
  cases.push_back({"int64_lists_one_row.parquet", tf::int64_list_table(1, 8, 9), {}, 1});
  return cases;
}

class IndependentReaders : public ::testing::Test {
 protected:
  void SetUp() override {
    cases_ = make_cases();
    for (const Case& c : cases_) {
      ASSERT_TRUE(tf::write_table(dir_.file(c.name), c.table, c.options, c.name != "big.parquet"));
      // Our own reader agrees before anyone else looks.
      std::string error;
      const auto file = read_parquet_file(dir_.file(c.name), &error);
      ASSERT_TRUE(file) << error;
      ASSERT_TRUE(tf::same_table(*file, c.table)) << c.name;
    }
  }

  // The first result row of sql, run by DuckDB through node, as JSON (null on failure).
  json duckdb_first_row(const std::string& readers, const std::string& sql) {
    const std::string script = dir_.file("q.mjs");
    std::ofstream(script)
        << "import { DuckDBInstance } from "
        << json(readers + "/node_modules/@duckdb/node-api/lib/index.js").dump() << ";\n"
        << "const c = await (await DuckDBInstance.create(':memory:')).connect();\n"
        << "const r = await c.runAndReadAll(" << json(sql).dump() << ");\n"
        << "console.log(JSON.stringify(r.getRows()[0]));\n";
    if (run("/usr/bin/env node " + shell_quote(script), dir_.file("q.out"), dir_.file("q.err")) !=
        0) {
      ADD_FAILURE() << sql << ": " << slurp(dir_.file("q.err"));
      return nullptr;
    }
    return json::parse(slurp(dir_.file("q.out")), nullptr, false);
  }

  std::string file_list() const {
    std::string out;
    for (const Case& c : cases_) {
      out += ' ';
      out += shell_quote(dir_.file(c.name));
    }
    return out;
  }

  tf::TempDir dir_;
  std::vector<Case> cases_;
};

std::string expected_type(const ColumnSpec& s) {
  switch (s.type) {
    case ColumnType::kFloat32:
      return "FLOAT";
    case ColumnType::kInt64:
      return "BIGINT";
    case ColumnType::kFloat32List:
      return "FLOAT[]";
    case ColumnType::kInt64List:
      return "BIGINT[]";
  }
  return "?";
}

// Cell (row r, column c) exactly as both dump scripts print it: float32 as the 8 hex digits
// of its bits, int64 as a decimal string, a float32 list as one string of 8 hex digits per
// element, an int64 list as an array of decimal strings.
json expected_cell(const ColumnData& d, int64_t r) {
  const auto row = static_cast<std::size_t>(r);
  const auto n = static_cast<std::size_t>(d.spec.list_size);
  switch (d.spec.type) {
    case ColumnType::kFloat32:
      return hex32(d.floats[row]);
    case ColumnType::kInt64:
      return std::to_string(d.ints[row]);
    case ColumnType::kFloat32List: {
      std::string out;
      for (std::size_t i = 0; i < n; ++i) out += hex32(d.floats[row * n + i]);
      return out;
    }
    case ColumnType::kInt64List: {
      json out = json::array();
      for (std::size_t i = 0; i < n; ++i) out.push_back(std::to_string(d.ints[row * n + i]));
      return out;
    }
  }
  return "?";
}

TEST_F(IndependentReaders, DuckDbReadsEveryValueBitForBit) {
  const std::string readers = kSourceDir + "/tests/readers";
  if (!std::filesystem::exists(readers + "/node_modules/@duckdb/node-api")) {
    GTEST_SKIP() << readers << "/node_modules is missing: run ./egomi setup to install DuckDB "
                 << "(npm ci in tests/readers) so that Parquet files are checked by it";
  }
  if (run("/usr/bin/env node --version", dir_.file("node.out"), dir_.file("node.err")) != 0) {
    GTEST_SKIP() << "node not found (/usr/bin/env node): install Debian's nodejs to check "
                 << "Parquet files with DuckDB";
  }
  const int status =
      run("/usr/bin/env node " + shell_quote(readers + "/parquet_dump.mjs") + file_list(),
          dir_.file("dump.json"), dir_.file("dump.err"));
  ASSERT_EQ(status, 0) << slurp(dir_.file("dump.err"));
  const json dump = json::parse(slurp(dir_.file("dump.json")));
  ASSERT_EQ(dump["files"].size(), cases_.size());
  for (std::size_t k = 0; k < cases_.size(); ++k) {
    const Case& c = cases_[k];
    const json& f = dump["files"][k];
    SCOPED_TRACE(c.name + " (DuckDB " + dump["duckdb_version"].get<std::string>() + ")");
    // Schema as DuckDB infers it: dotted names intact, FLOAT / BIGINT / FLOAT[].
    ASSERT_EQ(f["columns"].size(), c.table.schema.size());
    for (std::size_t i = 0; i < c.table.schema.size(); ++i) {
      EXPECT_EQ(f["columns"][i]["name"], c.table.schema[i].name);
      EXPECT_EQ(f["columns"][i]["type"], expected_type(c.table.schema[i]));
    }
    // Every value.
    ASSERT_EQ(f["rows"].size(), static_cast<std::size_t>(c.table.rows));
    int mismatches = 0;
    for (int64_t r = 0; r < c.table.rows && mismatches < 5; ++r) {
      const json& row = f["rows"][static_cast<std::size_t>(r)];
      for (std::size_t i = 0; i < c.table.columns.size(); ++i) {
        const json want = expected_cell(c.table.columns[i], r);
        if (row[i] != want) {
          ADD_FAILURE() << "row " << r << " column '" << c.table.schema[i].name << "': DuckDB "
                        << row[i] << ", written " << want;
          ++mismatches;
        }
      }
    }
    // File metadata.
    EXPECT_EQ(f["file_metadata"]["created_by"], created_by());
    EXPECT_EQ(f["file_metadata"]["num_rows"], std::to_string(c.table.rows));
    EXPECT_EQ(f["file_metadata"]["num_row_groups"], std::to_string(c.row_groups));
    ASSERT_EQ(f["key_value_metadata"].size(), c.options.key_value_metadata.size());
    for (std::size_t i = 0; i < c.options.key_value_metadata.size(); ++i) {
      EXPECT_EQ(f["key_value_metadata"][i]["key"], c.options.key_value_metadata[i].first);
      EXPECT_EQ(f["key_value_metadata"][i]["value"], c.options.key_value_metadata[i].second);
    }
    // Column chunks: one per row group and column, codec, num_values, statistics.
    ASSERT_EQ(f["parquet_metadata"].size(),
              static_cast<std::size_t>(c.row_groups) * c.table.schema.size());
    const std::string codec = c.options.compression == Compression::kZstd ? "ZSTD" : "UNCOMPRESSED";
    for (const json& chunk : f["parquet_metadata"]) {
      EXPECT_EQ(chunk["compression"], codec);
      EXPECT_EQ(chunk["stats_null_count"], "0");
      const auto g = std::stoll(chunk["row_group_id"].get<std::string>());
      const auto col = static_cast<std::size_t>(std::stoll(chunk["column_id"].get<std::string>()));
      ASSERT_LT(col, c.table.schema.size());
      const ColumnData& d = c.table.columns[col];
      const int64_t first = g * c.options.row_group_rows;
      const int64_t rows = std::min(c.options.row_group_rows, c.table.rows - first);
      EXPECT_EQ(chunk["row_group_num_rows"], std::to_string(rows));
      const int64_t per_row = is_list(d.spec.type) ? d.spec.list_size : 1;
      EXPECT_EQ(chunk["num_values"], std::to_string(rows * per_row));
      if (is_int64(d.spec.type)) {
        const auto begin = d.ints.begin() + first * per_row;
        const auto [lo, hi] = std::minmax_element(begin, begin + rows * per_row);
        EXPECT_EQ(chunk["stats_min_value"], std::to_string(*lo));
        EXPECT_EQ(chunk["stats_max_value"], std::to_string(*hi));
      } else {
        // Float min/max as DuckDB prints them: absent when the chunk holds a NaN.
        const auto begin = d.floats.begin() + first * per_row;
        const auto end = begin + rows * per_row;
        if (std::any_of(begin, end, [](float v) { return std::isnan(v); })) {
          EXPECT_TRUE(chunk["stats_min_value"].is_null());
          EXPECT_TRUE(chunk["stats_max_value"].is_null());
        } else {
          const auto [lo, hi] = std::minmax_element(begin, end);
          ASSERT_TRUE(chunk["stats_min_value"].is_string()) << chunk.dump();
          EXPECT_EQ(std::strtof(chunk["stats_min_value"].get<std::string>().c_str(), nullptr), *lo);
          EXPECT_EQ(std::strtof(chunk["stats_max_value"].get<std::string>().c_str(), nullptr), *hi);
        }
      }
    }
  }
  // DuckDB's SQL over dotted list columns agrees with what was written.
  const std::string episode = dir_.file(cases_[0].name);
  EXPECT_EQ(duckdb_first_row(readers,
                             "SELECT count(*)::VARCHAR, min(len(\"observation.state\"))::VARCHAR, "
                             "max(len(\"observation.state\"))::VARCHAR, sum(frame_index)::VARCHAR "
                             "FROM read_parquet(" +
                                 sql_quote(episode) + ")"),
            json({"1000", "29", "29", "499500"}));
  // BIGINT[]: lengths, the int64 extremes, and a value no double holds (2^53 + 1, whose
  // neighbour 2^53 is never written) found by exact comparison.
  const Case& ids = cases_[5];
  ASSERT_EQ(ids.table.schema[0].type, ColumnType::kInt64List);
  const std::vector<int64_t>& v = ids.table.columns[0].ints;
  const auto n = static_cast<std::size_t>(ids.table.schema[0].list_size);
  const int64_t beyond_double = (int64_t{1} << 53) + 1;
  int64_t rows_with_it = 0;
  for (std::size_t r = 0; r < v.size() / n; ++r) {
    rows_with_it +=
        std::count(v.begin() + static_cast<std::ptrdiff_t>(r * n),
                   v.begin() + static_cast<std::ptrdiff_t>((r + 1) * n), beyond_double) > 0;
  }
  ASSERT_GT(rows_with_it, 0);
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  EXPECT_EQ(duckdb_first_row(
                readers,
                "SELECT count(*)::VARCHAR, min(len(\"sparks.keyframes\"))::VARCHAR, "
                "max(len(\"sparks.keyframes\"))::VARCHAR, "
                "min(list_min(\"sparks.keyframes\"))::VARCHAR, "
                "max(list_max(\"sparks.keyframes\"))::VARCHAR, "
                "count(*) FILTER (WHERE list_contains(\"sparks.keyframes\", 9007199254740993))"
                "::VARCHAR FROM read_parquet(" +
                    sql_quote(dir_.file(ids.name)) + ")"),
            json({"1000", "16", "16", std::to_string(*lo), std::to_string(*hi),
                  std::to_string(rows_with_it)}));
  // parquet_schema(): the element leaf is INT64, under a LIST group, for DuckDB too.
  const json& schema = dump["files"][5]["parquet_schema"];
  ASSERT_GE(schema.size(), 4u);
  EXPECT_EQ(schema[1]["name"], "sparks.keyframes");
  EXPECT_EQ(schema[1]["converted_type"], "LIST");
  EXPECT_EQ(schema[2]["repetition_type"], "REPEATED");
  EXPECT_EQ(schema[3]["name"], "element");
  EXPECT_EQ(schema[3]["type"], "INT64");
  EXPECT_EQ(schema[3]["repetition_type"], "REQUIRED");
}

TEST_F(IndependentReaders, PyArrowReadsEveryValueBitForBit) {
  if (run("/usr/bin/python3 -c 'import pyarrow.parquet'", dir_.file("pa.out"),
          dir_.file("pa.err")) != 0) {
    GTEST_SKIP() << "pyarrow is not importable by /usr/bin/python3 (Debian 12 does not package "
                 << "it): the pyarrow check is skipped";
  }
  const std::string script = kSourceDir + "/tests/integration/parquet/pyarrow_dump.py";
  ASSERT_EQ(run("/usr/bin/python3 " + shell_quote(script) + file_list(), dir_.file("pa.json"),
                dir_.file("pa.err")),
            0)
      << slurp(dir_.file("pa.err"));
  const json dump = json::parse(slurp(dir_.file("pa.json")));
  ASSERT_EQ(dump["files"].size(), cases_.size());
  for (std::size_t k = 0; k < cases_.size(); ++k) {
    const Case& c = cases_[k];
    const json& f = dump["files"][k];
    SCOPED_TRACE(c.name + " (pyarrow)");
    EXPECT_EQ(f["num_rows"], c.table.rows);
    EXPECT_EQ(f["num_row_groups"], c.row_groups);
    ASSERT_EQ(f["schema"].size(), c.table.schema.size());
    for (std::size_t i = 0; i < c.table.schema.size(); ++i) {
      const ColumnSpec& s = c.table.schema[i];
      const std::string type = s.type == ColumnType::kFloat32 ? "float"
                               : s.type == ColumnType::kInt64 ? "int64"
                               : s.type == ColumnType::kFloat32List
                                   ? "list<element: float not null>"
                                   : "list<element: int64 not null>";
      EXPECT_EQ(f["schema"][i], s.name + ": " + type + " not null");
    }
    for (const auto& [key, value] : c.options.key_value_metadata)
      EXPECT_EQ(f["metadata"][key], value);
    for (const ColumnData& d : c.table.columns) {
      const json& values = f["columns"][d.spec.name];
      ASSERT_EQ(values.size(), static_cast<std::size_t>(c.table.rows));
      for (int64_t r = 0; r < c.table.rows; ++r) {
        ASSERT_EQ(values[static_cast<std::size_t>(r)], expected_cell(d, r))
            << d.spec.name << " row " << r;
      }
    }
  }
}

}  // namespace
}  // namespace egomi::parquet
