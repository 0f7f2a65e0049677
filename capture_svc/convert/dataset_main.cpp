// egomi_dataset (`./egomi dataset ...`): operations on converted datasets.
//   merge OUT SHARD...   join datasets made with --shard i/N into one (dataset_merge.hpp)
//   check DATASET        verify every video against its parquet rows with libavformat
// Exit status 0 on success, 1 on failure, 2 on bad arguments.
#include <cstdio>

#include <CLI/CLI.hpp>

#include "capture_svc/convert/dataset_check.hpp"
#include "capture_svc/convert/dataset_merge.hpp"
#include "services/core/command_line.hpp"

int main(int argc, char** argv) {
  CLI::App app("Operations on LeRobot v2.1 datasets made by ./egomi convert", "egomi_dataset");
  app.require_subcommand(1);
  std::string out, dataset;
  std::vector<std::string> shards;
  CLI::App* merge = app.add_subcommand("merge", "join sharded datasets with consistent indices");
  merge->add_option("out", out, "merged dataset folder")->required();
  merge->add_option("shards", shards, "shard dataset folders")->required();
  CLI::App* check = app.add_subcommand("check", "check that each video has one frame per row at pts = i/fps");
  check->add_option("dataset", dataset, "dataset folder")->required();
  if (const auto status = egomi::parse_command_line(app, argc, argv)) return *status;
  if (merge->parsed()) {
    const egomi::convert::MergeResult r = egomi::convert::merge_datasets(out, shards);
    if (!r.ok) {
      std::fprintf(stderr, "dataset merge: %s\n", r.error.c_str());
      return 1;
    }
    std::printf("dataset merge: %s: %lld episodes, %lld frames, %lld tasks from %zu shards\n", out.c_str(),
                static_cast<long long>(r.published.episodes), static_cast<long long>(r.published.frames),
                static_cast<long long>(r.published.tasks), shards.size());
    return 0;
  }
  const egomi::convert::DatasetCheck c = egomi::convert::check_dataset(dataset);
  for (const std::string& p : c.problems) std::printf("  %s\n", p.c_str());
  std::printf("dataset check: %s: %lld episodes, %lld videos checked, %zu problems\n", dataset.c_str(),
              static_cast<long long>(c.episodes), static_cast<long long>(c.videos), c.problems.size());
  return c.problems.empty() ? 0 : 1;
}
