// egomi_sparks_index (./egomi sparks index DATASET): writes the SPARKS keyframe column into
// a converted dataset (dataset_indexer.hpp, docs/sparks.md). Parameters from --config's
// sparks_svc.selection (the service's), overridable per flag.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>

#include "services/config/config.hpp"
#include "services/core/command_line.hpp"
#include "sparks_svc/dataset_indexer.hpp"
#include "sparks_svc/sparks_config.hpp"

int main(int argc, char** argv) {
  using namespace egomi::sparks;
  CLI::App app("SPARKS keyframe indices for a converted LeRobot v2.1 dataset");
  std::string dataset, config_path, section = "sparks_svc";
  int lookback = -1, keyframes = -1;
  double alpha = -1.0;
  app.add_option("dataset", dataset, "dataset folder (./egomi convert's output)")->required();
  app.add_option("--config", config_path, "YAML file whose <section>.selection sets the parameters");
  app.add_option("--section", section, "section of --config (default sparks_svc)");
  app.add_option("--lookback", lookback, "L, overrides the config");
  app.add_option("--keyframes", keyframes, "K, overrides the config");
  app.add_option("--alpha", alpha, "alpha, overrides the config");
  if (const auto status = egomi::parse_command_line(app, argc, argv)) return *status;
  SparksParams params;
  try {
    if (!config_path.empty()) {
      const auto file = egomi::config::ConfigFile::load(config_path);
      const auto s = file.section(section);
      const auto selection = s.optional_child("selection");
      params = read_sparks_params(selection);
      selection.finish();  // a misspelt parameter is an error, not a default
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  if (lookback > 0) params.lookback_L = lookback;
  if (keyframes > 0) params.keyframes_K = keyframes;
  if (alpha >= 0.0) params.alpha = alpha;
  if (const std::string e = validate(params); !e.empty()) {
    std::fprintf(stderr, "%s\n", e.c_str());
    return 2;
  }
  const IndexReport r = index_dataset(dataset, params);
  if (!r.error.empty()) {
    std::fprintf(stderr, "sparks index: %s\n", r.error.c_str());
    return 1;
  }
  std::printf("%s: %d episodes, %lld frames indexed into %s (L %d, K %d); %.2f keyframes per row on "
              "average; %llu rows without a usable head pose\n",
              dataset.c_str(), r.episodes, static_cast<long long>(r.frames), kKeyframesKey, params.lookback_L,
              params.keyframes_K, r.mean_keyframes, static_cast<unsigned long long>(r.skipped_non_finite));
  return 0;
}
