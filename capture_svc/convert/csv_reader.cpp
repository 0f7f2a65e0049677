// CSV files of raw episodes: header, then lines of numbers (see csv_reader.hpp).
#include "capture_svc/convert/csv_reader.hpp"

#include <charconv>
#include <limits>
#include <fstream>
#include <sstream>

namespace egomi::convert {

std::optional<std::size_t> CsvTable::column(std::string_view name) const {
  for (std::size_t i = 0; i < header_.size(); ++i) {
    if (header_[i] == name) return i;
  }
  return std::nullopt;
}

struct CsvParser {
  static std::string parse(const std::string& path, const std::string& text, CsvTable& t) {
    std::size_t pos = 0;
    std::size_t line_no = 1;
    const std::size_t header_end = text.find('\n');
    if (header_end == std::string::npos) return path + ": no header line";
    for (std::size_t b = 0; b <= header_end;) {
      std::size_t e = text.find_first_of(",\n", b);
      t.header_.push_back(text.substr(b, e - b));
      b = e + 1;
      if (e == header_end) break;
    }
    pos = header_end + 1;
    const std::size_t n = t.header_.size();
    while (pos < text.size()) {
      ++line_no;
      const std::size_t end = text.find('\n', pos);
      if (end == std::string::npos) {
        return path + ": line " + std::to_string(line_no) + " is not terminated (file cut short)";
      }
      std::size_t field = 0;
      std::size_t b = pos;
      while (true) {
        std::size_t e = text.find(',', b);
        if (e == std::string::npos || e > end) e = end;
        if (field >= n) {
          return path + ": line " + std::to_string(line_no) + " has more than " + std::to_string(n) + " fields";
        }
        const char* first = text.data() + b;
        const char* last = text.data() + e;
        int64_t iv = 0;
        double dv = 0.0;
        auto ir = std::from_chars(first, last, iv);
        if (ir.ec == std::errc() && ir.ptr == last) {
          dv = static_cast<double>(iv);
        } else {
          iv = 0;
          auto dr = std::from_chars(first, last, dv);
          if (dr.ec != std::errc() || dr.ptr != last) {
            // from_chars rejects "nan"/"inf" only in some spellings; accept std::to_chars's.
            const std::string_view s(first, static_cast<std::size_t>(last - first));
            if (s == "nan" || s == "-nan") {
              dv = std::numeric_limits<double>::quiet_NaN();
            } else if (s == "inf") {
              dv = std::numeric_limits<double>::infinity();
            } else if (s == "-inf") {
              dv = -std::numeric_limits<double>::infinity();
            } else {
              return path + ": line " + std::to_string(line_no) + ", column " + t.header_[field] +
                     ": not a number: '" + std::string(s) + "'";
            }
          }
        }
        t.values_.push_back(dv);
        t.integers_.push_back(iv);
        ++field;
        if (e == end) break;
        b = e + 1;
      }
      if (field != n) {
        return path + ": line " + std::to_string(line_no) + " has " + std::to_string(field) + " fields, the header " +
               std::to_string(n);
      }
      ++t.rows_;
      pos = end + 1;
    }
    return {};
  }
};

CsvReadResult read_csv(const std::string& path, const std::vector<std::string>& required) {
  CsvReadResult r;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    r.error = path + ": cannot open";
    return r;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  CsvTable t;
  r.error = CsvParser::parse(path, ss.str(), t);
  if (!r.error.empty()) return r;
  for (const std::string& c : required) {
    if (!t.column(c)) {
      r.error = path + ": no column '" + c + "'";
      return r;
    }
  }
  r.table = std::move(t);
  return r;
}

}  // namespace egomi::convert
