// Converts one raw episode into a *staged* episode of the dataset (docs/convert.md,
// "Staging, resume and merge"): validation and transforms (episode_plan), one LeRobot video
// per camera (lerobot_video), the frames' parquet without the dataset-wide indices, and an
// episode.json with the statistics, the per-camera facts and a trajectory for the report.
// Everything is written under `<dataset>/.egomi/staged/<raw name>.tmp/` and renamed to
// `<raw name>/` when complete, so a killed run never leaves a half episode; a rejected
// episode leaves `<dataset>/.egomi/rejected/<raw name>.json` with its reasons. Both record
// the settings fingerprint: a later run with the same settings skips the episode.
//
// Threading: convert_episode runs on several threads at once, one episode each.
#pragma once

#include <semaphore>
#include <string>

#include <nlohmann/json.hpp>

#include "capture_svc/convert/convert_settings.hpp"
#include "capture_svc/convert/rejection.hpp"

namespace egomi::convert {

enum class OutcomeKind { kConverted, kRejected, kResumed, kResumedRejected, kFailed };

struct EpisodeOutcome {
  OutcomeKind kind = OutcomeKind::kFailed;
  std::string raw_name;
  std::string raw_path;
  Reasons reasons;          // rejected: why
  std::string error;        // failed: an I/O error writing the dataset (not the episode's fault)
  int64_t frames = 0;       // dataset rows
  double duration_s = 0.0;  // recorded time covered
};

// Paths inside a dataset of the staging area.
std::string staging_dir(const std::string& dataset);
std::string staged_episode_dir(const std::string& dataset, const std::string& raw_name);
std::string rejected_marker(const std::string& dataset, const std::string& raw_name);

// The cameras of an episode are written in parallel, each holding one of `video_slots`
// while it decodes and encodes (the run shares --jobs slots over all episodes, so the cores
// stay busy with one long episode as with many short ones); nullptr: one after the other.
EpisodeOutcome convert_episode(const std::string& raw_folder, const std::string& dataset,
                               const ConvertSettings& settings, std::counting_semaphore<>* video_slots = nullptr);

}  // namespace egomi::convert
