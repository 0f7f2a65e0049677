// The exit-status convention of every egomi executable for its command line: --help and
// --version exit 0, a bad or missing argument exits 2 with CLI11's message. Header-only
// (CLI11 is); include it from executables that link CLI11::CLI11.
#pragma once

#include <optional>

#include <CLI/CLI.hpp>

namespace egomi {

// Parses argv into app. nullopt: go on; otherwise the status main() returns.
inline std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  return std::nullopt;
}

}  // namespace egomi
