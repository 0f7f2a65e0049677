// egomi_sparks_eval (./egomi sparks eval): keyframe recall of SPARKS, a fixed window and a
// uniform stride on scripted memory-task episodes (memory_eval.hpp); a table on stdout,
// eval.json and eval.svg in --output.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "services/config/config.hpp"
#include "services/core/command_line.hpp"
#include "sparks_svc/eval_report.hpp"
#include "sparks_svc/sparks_config.hpp"

int main(int argc, char** argv) {
  using namespace egomi::sparks;
  CLI::App app("SPARKS evaluation on the scripted memory task (./egomi synth --task memory's motion)");
  EvalOptions o;
  o.lookbacks_L = {25, 50, 100, 200};
  std::string output = "sparks_eval", config_path;
  app.add_option("--episodes", o.episodes, "episodes (seeds first-seed ..)")->check(CLI::Range(1, 100000));
  app.add_option("--first-seed", o.first_seed, "seed of the first episode");
  app.add_option("--fps", o.fps, "steps per second (the dataset rate)")->check(CLI::Range(1.0, 1000.0));
  app.add_option("--lookback", o.lookbacks_L, "lookback windows L to compare")->check(CLI::Range(1, 10000));
  app.add_option("--keyframes", o.params.keyframes_K, "K")->check(CLI::Range(1, 8));
  app.add_option("--config", config_path, "YAML file whose sparks_svc.selection sets the other parameters");
  app.add_option("--min-visible", o.min_visible_fraction, "fraction of the side table in view for a frame to show it")
      ->check(CLI::Range(0.01, 1.0));
  app.add_option("--output", output, "folder for eval.json and eval.svg");
  if (const auto status = egomi::parse_command_line(app, argc, argv)) return *status;
  try {
    if (!config_path.empty()) {
      const int K = o.params.keyframes_K;
      const auto file = egomi::config::ConfigFile::load(config_path);
      const auto selection = file.section("sparks_svc").optional_child("selection");
      o.params = read_sparks_params(selection);
      selection.finish();
      if (app.count("--keyframes") > 0) o.params.keyframes_K = K;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  if (const std::string e = validate(o.params); !e.empty()) {
    std::fprintf(stderr, "%s\n", e.c_str());
    return 2;
  }
  const EvalResult r = run_memory_eval(o);
  std::fputs(eval_table(r).c_str(), stdout);
  std::error_code ec;
  std::filesystem::create_directories(output, ec);
  const std::string json_path = output + "/eval.json", svg_path = output + "/eval.svg";
  std::ofstream(json_path) << eval_json(r).dump(2) << "\n";
  std::ofstream(svg_path) << eval_svg(r);
  if (!std::ifstream(json_path) || !std::ifstream(svg_path)) {
    std::fprintf(stderr, "sparks eval: cannot write into '%s'\n", output.c_str());
    return 1;
  }
  std::printf("wrote %s and %s\n", json_path.c_str(), svg_path.c_str());
  return 0;
}
