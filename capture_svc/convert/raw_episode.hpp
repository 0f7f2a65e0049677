// A raw episode read into memory for conversion (docs/raw_episode.md, format version 1):
// meta.json's fields the converter needs, the pose/trigger stream, both measured gripper
// streams and every camera's frame stamps. Videos stay on disk (only their paths are kept):
// the streams of even a long episode are a few MB, the frames are not.
//
// Threading: plain data; read_raw_episode is a pure function over the file system.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "services/math/vr_alignment.hpp"

namespace egomi::convert {

// One row of streams/vr.csv: X_VH, X_VG left/right in the VR world V (robot convention).
struct VrRow {
  int64_t stamp_ns = 0;
  bool head_tracked = false, left_tracked = false, right_tracked = false;
  Eigen::Vector3d p_VH, p_VGl, p_VGr;
  Eigen::Quaterniond q_VH, q_VGl, q_VGr;
  double trigger_left = 0.0, trigger_right = 0.0;
};

// One row of streams/gripper_<side>.csv (measured closure, 0 open .. 1 closed).
struct GripperRow {
  int64_t stamp_ns = 0;
  double closure = 0.0;
};

struct RawCamera {
  std::string name;                 // head, wrist_left, wrist_right
  std::string video_path;           // absolute; empty when meta.json names no file
  double fps = 0.0;                 // nominal, from meta.json
  int width_px = 0, height_px = 0;
  int64_t frames_dropped = 0;       // recorder's queue-full drops (meta.json counter)
  std::vector<int64_t> stamp_ns;    // frames.csv, row i = decoded frame i
};

struct RawEpisode {
  std::string path;                 // the folder
  std::string name;                 // folder name without a `.partial` suffix
  bool partial = false;             // the folder still has its `.partial` name
  int format_version = 0;
  bool complete = false;
  std::string task_prompt;
  std::string software_version;
  math::RigCalibration rig;
  std::string rig_source;
  std::vector<RawCamera> cameras;
  std::vector<VrRow> vr;
  std::vector<GripperRow> gripper_left, gripper_right;
};

// What made an episode unreadable (missing file, bad JSON, a malformed CSV line), with the
// file and line. Reading never throws.
struct ReadResult {
  std::optional<RawEpisode> episode;
  std::string error;
};

ReadResult read_raw_episode(const std::string& folder);

// The folders under raw_dir whose name starts with `episode_` (complete or `.partial`),
// sorted by name (= by start time and sequence number).
std::vector<std::string> discover_raw_episodes(const std::string& raw_dir);

}  // namespace egomi::convert
