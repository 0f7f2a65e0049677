// Text into HTML or SVG markup: <, >, & and " as entities. The reports (conversion report,
// episode report) and their inline SVG plots share it.
#pragma once

#include <string>
#include <string_view>

namespace egomi {

inline std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace egomi
