// egomi_convert (`./egomi convert RAW_DIR DATASET`): raw episodes -> validated LeRobot v2.1
// dataset. Exit status: 0 when every episode of the shard was converted or rejected and the
// dataset was published (rejections are normal: they are listed, not failures), 1 when the
// run could not finish (I/O error, settings mismatch), 2 on bad arguments.
#include <cstdio>
#include <thread>

#include <CLI/CLI.hpp>

extern "C" {
#include <libavutil/log.h>
}

#include "capture_svc/convert/convert_run.hpp"
#include "capture_svc/convert/progress.hpp"
#include "capture_svc/lerobot_video/libav_util.hpp"
#include "services/config/config_error.hpp"
#include "services/core/command_line.hpp"

namespace {

int print_summary(const egomi::convert::RunResult& r) {
  const auto& t = r.report["totals"];
  std::printf("convert: %s: %lld episodes (%lld frames) in the dataset; this run: %lld converted, %lld resumed, "
              "%lld rejected, %lld failed, %.1f s, %.1fx real time\n",
              r.report.value("dataset", std::string()).c_str(), t.value("dataset_episodes", 0LL),
              t.value("dataset_frames", 0LL), t.value("converted", 0LL), t.value("resumed", 0LL),
              t.value("rejected", 0LL), t.value("failed", 0LL), r.wall_s, t.value("x_real_time", 0.0));
  for (const auto& e : r.report["rejected"]) {
    std::printf("  rejected %s:\n", e["raw_episode"].get<std::string>().c_str());
    for (const auto& reason : e["reasons"]) {
      std::printf("    %-22s %s\n", reason["code"].get<std::string>().c_str(), reason["message"].get<std::string>().c_str());
    }
  }
  std::printf("report: %s/conversion_report.html\n", r.report.value("dataset", std::string()).c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Converts raw episodes into a validated LeRobot v2.1 dataset (docs/convert.md)", "egomi_convert");
  egomi::convert::RunOptions o;
  std::string shard = "0/1", codec = "av1", config_file, progress = "auto";
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  app.add_option("raw_dir", o.raw_dir, "folder of raw episodes (docs/raw_episode.md)")->required();
  app.add_option("dataset", o.dataset, "dataset folder (created; resumed if it exists)")->required();
  app.add_option("--jobs", jobs, "episodes converted in parallel (default: CPU count)")->check(CLI::Range(1, 256));
  app.add_option("--shard", shard, "i/N: convert only the episodes at positions i, i+N, ... (merge with ./egomi dataset merge)");
  app.add_option("--codec", codec, "av1 (libsvtav1, LeRobot's default) or h264")->check(CLI::IsMember({"av1", "h264"}));
  app.add_option("--config", config_file, "YAML file whose convert: section overrides the defaults");
  bool no_remux = false;
  app.add_flag("--no-remux", no_remux, "always re-encode, even when the recorded timing is exact");
  app.add_option("--progress", progress, "auto (bar on a terminal), bar, or lines")->check(CLI::IsMember({"auto", "bar", "lines"}));
  if (const auto status = egomi::parse_command_line(app, argc, argv)) return *status;
  const auto s = egomi::convert::parse_shard(shard);
  if (!s) {
    std::fprintf(stderr, "convert: --shard '%s': expected i/N with 0 <= i < N\n", shard.c_str());
    return 2;
  }
  o.shard = *s;
  o.jobs = jobs;
  try {
    if (!config_file.empty()) o.settings = egomi::convert::load_convert_settings(config_file, o.settings);
  } catch (const egomi::config::ConfigError& e) {
    std::fprintf(stderr, "convert: %s\n", e.what());
    return 2;
  }
  if (app.count("--codec")) o.settings.codec = codec == "av1" ? egomi::convert::OutputCodec::kAv1 : egomi::convert::OutputCodec::kH264;
  if (no_remux) o.settings.allow_remux = false;
  o.interactive = progress == "bar" || (progress == "auto" && egomi::convert::Progress::is_terminal(stderr));
  // libav's own messages would break the progress bar; every problem it sees reaches the
  // report as a reason with libav's error text.
  egomi::lerobot_video::quiet_libav_log();
  av_log_set_level(AV_LOG_QUIET);
  const egomi::convert::RunResult r = egomi::convert::run_conversion(o);
  if (!r.report.is_null()) print_summary(r);
  if (!r.ok) {
    std::fprintf(stderr, "convert: %s\n", r.error.c_str());
    return 1;
  }
  return 0;
}
