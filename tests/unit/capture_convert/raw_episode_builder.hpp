// Test support of the conversion tests: records a small raw episode through the real
// recorder (EpisodeRecorder: the same files the service writes) from a scripted motion, and
// edits its files afterwards to inject faults (a CSV line replaced, a video cut short,
// meta.json changed). A temporary folder holds everything and is removed at the end.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "tests/support/temp_dir.hpp"

namespace egomi::convert::test {

// Poses at time t (seconds from the start), in the VR world V (robot convention, z up).
struct Motion {
  Eigen::Isometry3d X_VH = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_VGl = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_VGr = Eigen::Isometry3d::Identity();
  double trigger_left = 0.0, trigger_right = 0.0;
  double closure_left = 0.0, closure_right = 0.0;
};

struct EpisodeScript {
  double duration_s = 3.0;
  double camera_fps = 30.0;
  double vr_hz = 90.0;
  double vr_phase_s = 0.0;                 // VR stamps offset from the camera grid
  int width_px = 64, height_px = 48;
  std::vector<std::string> cameras = {"head", "wrist_left", "wrist_right"};
  std::vector<int> skip_frames;            // camera frame numbers never recorded (all cameras)
  std::function<Motion(double)> motion;    // default: a gentle motion with hands forward
  nlohmann::json rig_calibration;          // null: identity (meta.json's default)
  std::string task = "pick up the can";
};

// A slow, smooth motion with both hands' z axes forward (+x): alignment yaw 0.
Motion default_motion(double t);

using egomi::testing::TempDir;

// Records one episode under output_dir; returns its folder. Throws on recorder failure.
std::string record_episode(const std::string& output_dir, const EpisodeScript& script);

// File edits for faults.
void replace_csv_field(const std::string& file, std::size_t data_row, const std::string& column, const std::string& value);
void truncate_file(const std::string& file, double keep_fraction);
void edit_meta(const std::string& folder, const std::function<void(nlohmann::json&)>& edit);

// An orientation whose z axis (the TCP approach axis) points at yaw `yaw_rad` in the
// horizontal plane (x axis down), as a hand reaching forward holds it.
Eigen::Matrix3d horizontal_approach(double yaw_rad);

}  // namespace egomi::convert::test
