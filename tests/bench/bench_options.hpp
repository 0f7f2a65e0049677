// The command-line options every benchmark takes: --json FILE (where ./egomi bench writes
// the results) and --quick (the short run ctest does so that no benchmark rots).
#pragma once

#include <CLI/CLI.hpp>

#include <string>

namespace egomi::bench {

struct BenchOptions {
  std::string json_path;  // empty: no JSON file
  bool quick = false;
};

inline void add_bench_options(CLI::App& app, BenchOptions& options) {
  app.add_option("--json", options.json_path, "write the results here");
  app.add_flag("--quick", options.quick, "a short run (CI smoke)");
}

}  // namespace egomi::bench
