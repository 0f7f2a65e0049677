// ParquetError: the exception the parquet decoders throw inside this library when bytes are
// malformed, truncated or outside the supported subset. It never leaves the public API:
// read_parquet_file() and Writer turn it into an error string.
#pragma once

#include <stdexcept>
#include <string>

namespace egomi::parquet {

class ParquetError : public std::runtime_error {
 public:
  explicit ParquetError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace egomi::parquet
