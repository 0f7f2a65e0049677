// Settings of the conversion pipeline: the dataset grid, the validation thresholds and the
// output codec. Built-in defaults, optionally overridden by the `convert:` section of a
// config file (deploy/config/capture_svc.yaml ships one), then by command-line flags.
// docs/convert.md explains every threshold.
//
// Threading: plain data.
#pragma once

#include <string>

#include "services/math/rot6d.hpp"
#include "services/math/trigger_mapping.hpp"
#include "sparks_svc/sparks_params.hpp"

namespace egomi::convert {

struct ValidationSettings {
  double max_frame_gap_periods = 1.5;   // camera: a stamp gap over this many 1/fps periods
  double max_fps_deviation = 0.02;      // camera: |median-interval fps / meta fps - 1|
  double max_pose_gap_s = 0.1;          // VR: longest time without a tracked sample of a body
  double max_gripper_gap_s = 0.1;       // measured gripper stream
  double max_step_translation_m = 0.05; // VR: between two consecutive tracked samples
  double max_step_rotation_rad = 0.35;
  double min_length_s = 2.0;            // after trimming to the time all streams cover
  // Longer episodes are rejected: at 1024 s float32 timestamps are coarser than the 1e-4 s
  // LeRobot's loader checks steps against.
  double max_length_s = 1000.0;
  double max_quaternion_norm_error = 1e-3;
};

enum class OutputCodec { kAv1, kH264 };

struct ConvertSettings {
  int fps = 30;                                   // the dataset grid
  math::Rot6dLayout rot6d_layout = math::kDefaultRot6dLayout;
  double trigger_dead_band = math::kDefaultTriggerDeadBand;
  ValidationSettings validation;
  OutputCodec codec = OutputCodec::kAv1;
  int crf = -1;                                   // -1: the codec's default (AV1 30, H.264 23)
  std::string preset;                             // empty: the codec's default (AV1 "12", H.264 "veryfast")
  bool allow_remux = true;                        // h264 datasets: copy the recorded stream when its timing is exact
  std::string robot_type = "egomi_rby1_yam";
  sparks::SparksParams sparks;                    // the observation.sparks_keyframes column (docs/sparks.md)
};

// Reads `section` ("convert") of a config file over `base`; ConfigError on bad values or
// unknown keys.
ConvertSettings load_convert_settings(const std::string& config_file, const ConvertSettings& base,
                                      const std::string& section = "convert");

// Every setting that changes the dataset's content, as one canonical JSON string: a resumed
// or merged dataset must have been made with the same one.
std::string settings_fingerprint(const ConvertSettings& s);

const char* codec_name(OutputCodec c);

}  // namespace egomi::convert
