// What a raw episode's meta.json records besides its counters: the format version, the
// software version, the rig calibration and the task prompt (docs/raw_episode.md).
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "capture_svc/recorder/samples.hpp"

namespace egomi::recorder {

// Version of the raw episode layout; bumped on any change a reader must know about.
inline constexpr int kRawEpisodeFormatVersion = 1;
inline constexpr const char* kRawEpisodeFormat = "egomi-raw-episode";

// The CMake project version this library was built from.
const char* software_version();

// The fixed transforms of the capture rig (services/math RigCalibration, as poses):
// G controller grip, F gripper flange, T tool centre point, H headset, C head camera.
struct RigCalibration {
  PoseSample X_GF_left;
  PoseSample X_GF_right;
  PoseSample X_FT_left;
  PoseSample X_FT_right;
  PoseSample X_HC;
  std::string source;      // where it came from (file, "identity"), free text
};

struct EpisodeMeta {
  std::string task_prompt;                 // UTF-8 instruction, e.g. "pick up the can"
  RigCalibration rig;
  std::string software_version = recorder::software_version();
  std::string start_source;                // "button", "cli", "synth", ...: free text
  nlohmann::json extra = nlohmann::json::object();  // producer's own fields, kept as given
};

nlohmann::json pose_to_json(const PoseSample& X);
nlohmann::json rig_to_json(const RigCalibration& rig);

}  // namespace egomi::recorder
