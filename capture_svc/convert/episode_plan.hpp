// Validation and the paper's transforms for one raw episode: every check of docs/convert.md
// (reasons collected, not just the first), then the exact 1/fps grid over the time all
// streams cover, each camera's frame for each grid step (nearest capture stamp), the
// VR-to-base alignment from the first step, the calibration chain, and the 29-D state
// (measured grips) and action (trigger intent) per step in the base frame.
//
// Threading: a pure function.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "capture_svc/convert/convert_settings.hpp"
#include "capture_svc/convert/raw_episode.hpp"
#include "capture_svc/convert/rejection.hpp"
#include "services/math/vr_alignment.hpp"

namespace egomi::convert {

using Row29 = std::array<float, 29>;

struct CameraPlan {
  std::string name;
  std::string video_path;
  int width_px = 0, height_px = 0;
  std::vector<int64_t> source_frame_of_row;  // decoded frame shown at each grid step
  int64_t source_frames = 0;
  bool identity = false;                     // row i = frame i for every recorded frame
  double max_offset_s = 0.0;                 // largest |capture stamp - grid time| used
  double measured_fps = 0.0;                 // from the median frame interval
  double max_gap_s = 0.0;
};

struct EpisodePlan {
  std::string name;                // the raw episode's name
  std::string task;
  int64_t t0_ns = 0;               // grid time 0 (CLOCK_REALTIME ns)
  int fps = 30;
  std::vector<CameraPlan> cameras;
  std::vector<Row29> state;        // one per grid step
  std::vector<Row29> action;
  math::VrAlignment alignment;
  double trimmed_start_s = 0.0;    // recording time cut before the grid / after it
  double trimmed_end_s = 0.0;
  std::size_t frames() const { return state.size(); }
};

struct PlanResult {
  std::optional<EpisodePlan> plan;
  Reasons reasons;                 // empty exactly when plan is set
};

PlanResult plan_episode(const RawEpisode& raw, const ConvertSettings& settings);

}  // namespace egomi::convert
