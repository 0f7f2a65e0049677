// CsvLine: builds one comma-separated line with exact number formatting (std::to_chars:
// shortest text that reads back to the same double or float), no locale, no allocation
// once the capacity is reached. The streams of a raw episode are made of these.
//
// Threading: a plain value; one thread at a time.
#pragma once

#include <charconv>
#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>

namespace egomi::recorder {

class CsvLine {
 public:
  CsvLine() { text_.reserve(512); }

  void clear() {
    text_.clear();
    first_ = true;
  }
  template <class T>
  requires std::is_arithmetic_v<T>
  CsvLine& add(T value) {
    separator();
    if constexpr (std::is_same_v<T, bool>) {
      text_.push_back(value ? '1' : '0');
    } else {
      char buf[64];
      std::to_chars_result r{};
      if constexpr (std::is_same_v<T, uint8_t> || std::is_same_v<T, int8_t>) {
        r = std::to_chars(buf, buf + sizeof buf, static_cast<int>(value));
      } else {
        r = std::to_chars(buf, buf + sizeof buf, value);
      }
      text_.append(std::string_view(buf, static_cast<std::size_t>(r.ptr - buf)));
    }
    return *this;
  }
  // A field copied as is: the caller guarantees it holds no comma, quote or newline.
  CsvLine& add_raw(std::string_view field) {
    separator();
    text_.append(field);
    return *this;
  }
  // The line with its terminating '\n'.
  std::string_view finish() {
    text_.push_back('\n');
    return text_;
  }
  std::string_view text() const { return text_; }

 private:
  void separator() {
    if (!first_) text_.push_back(',');
    first_ = false;
  }

  std::string text_;
  bool first_ = true;
};

}  // namespace egomi::recorder
