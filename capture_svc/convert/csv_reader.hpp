// Reads the raw episode's line-oriented files (docs/raw_episode.md: a header naming the
// columns, then `\n`-terminated lines of numbers, no quoting) into columns looked up by
// header name, so a reader does not depend on column order.
//
// Threading: plain data; read_csv is a pure function.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace egomi::convert {

class CsvTable {
 public:
  // Index of the column called `name`, or nullopt.
  std::optional<std::size_t> column(std::string_view name) const;
  std::size_t rows() const { return rows_; }
  std::size_t columns() const { return header_.size(); }
  // Value of row r, column c, as parsed: integers exactly (int64 range), others as double.
  double number(std::size_t r, std::size_t c) const { return values_[r * header_.size() + c]; }
  int64_t integer(std::size_t r, std::size_t c) const { return integers_[r * header_.size() + c]; }

 private:
  friend struct CsvParser;
  std::vector<std::string> header_;
  std::vector<double> values_;
  std::vector<int64_t> integers_;   // the exact value where the field is an integer, else 0
  std::size_t rows_ = 0;
};

struct CsvReadResult {
  std::optional<CsvTable> table;
  std::string error;   // "<file>: line N: ..." on a malformed line or a missing header
};

// Every column named in `required` must be present. A last line without `\n` (cut by a
// crash) is an error here: complete episodes never have one.
CsvReadResult read_csv(const std::string& path, const std::vector<std::string>& required);

}  // namespace egomi::convert
