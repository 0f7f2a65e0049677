// egomi_synth (`./egomi synth`): the scripted operator records raw episodes of the paper's
// tasks through the real recorder (EpisodeRecorder) with the simulated cameras, so the
// conversion pipeline and everything after it can be exercised without a person or a rig.
// Deterministic per seed (the scene, the motion, the faults); optional faults:
//   dropped_frames   about 5 % of camera frames are never handed to the recorder
//   tracking_glitch  two bursts of 15 VR frames with a controller untracked and a pose jump
//   cutoff           the episode is stopped at 60 % of the task (complete but unfinished)
// Real time by default; --speed runs faster, never faster than the encoders (the operator
// waits for room in the recorder's queues, so no frame is lost to speed).
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <thread>

#include "capture_svc/camera/scene_renderer.hpp"
#include "capture_svc/camera/tabletop_scene.hpp"
#include "capture_svc/recorder/episode_recorder.hpp"
#include "capture_svc/synth/operator_script.hpp"
#include "services/core/clock.hpp"
#include "services/core/command_line.hpp"

namespace {

using egomi::capture::OperatorSample;
using egomi::capture::OperatorScript;
using egomi::capture::SceneLayout;
using egomi::capture::SynthTask;
namespace rec = egomi::recorder;
namespace cam = egomi::camera;

constexpr double kCameraFps = 30.0;
constexpr int kVrPerFrame = 3;       // VR at 90 Hz
constexpr double kGripperLag_s = 0.08;  // the measured closure follows the trigger

rec::PoseSample to_sample(const Eigen::Isometry3d& X) {
  rec::PoseSample p;
  const Eigen::Quaterniond q(X.linear());
  p.position_m = {X.translation().x(), X.translation().y(), X.translation().z()};
  p.orientation_xyzw = {q.x(), q.y(), q.z(), q.w()};
  return p;
}

// The camera scene for `seed`, with the side can painted in the colour of one table can (the
// memory task's cue), and the operator script's layout read from the same boxes.
struct SynthScene {
  cam::TabletopScene scene;
  SceneLayout layout;
};

SynthScene make_scene(uint32_t seed) {
  const cam::TabletopScene base = cam::TabletopScene::make_default(seed);
  std::vector<const cam::SceneBox*> cans;
  for (const auto& b : base.boxes()) {
    if (b.name.rfind("can_", 0) == 0 && b.name != "can_side") cans.push_back(&b);
  }
  std::mt19937 rng(seed ^ 0x5eedu);
  const cam::SceneBox* cue = cans[std::uniform_int_distribution<std::size_t>(0, cans.size() - 1)(rng)];
  SynthScene out;
  for (auto b : base.boxes()) {
    if (b.name == "can_side") {
      b.rgb = cue->rgb;
      out.layout.side_can_W = b.p_WB - Eigen::Vector3d(0, 0, b.size_m.z() / 2);
    } else if (b.name.rfind("can_", 0) == 0) {
      out.layout.cans_W.push_back(b.p_WB - Eigen::Vector3d(0, 0, b.size_m.z() / 2));
      out.layout.can_colours.push_back(b.name.substr(4));
    } else if (b.name == "bin_left") {
      out.layout.bin_left_W = b.p_WB;
    } else if (b.name == "bin_right") {
      out.layout.bin_right_W = b.p_WB;
    }
    out.scene.add(b);
  }
  out.layout.side_can_colour = cue->name.substr(4);
  return out;
}

// A wrist camera above the grip, looking along the grip's x and a little down.
Eigen::Isometry3d wrist_camera(const Eigen::Isometry3d& X_WG) {
  Eigen::Isometry3d X_GC = Eigen::Isometry3d::Identity();
  X_GC.translation() = Eigen::Vector3d(-0.05, 0.0, 0.08);
  X_GC.linear() = Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return X_WG * X_GC;
}

// Body axes (x forward, y left, z up) to the renderer's optical axes (x right, y down, z fwd).
Eigen::Isometry3d optical(const Eigen::Isometry3d& X_WB) {
  Eigen::Matrix3d R_BO;
  R_BO << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Eigen::Isometry3d X = X_WB;
  X.linear() = X_WB.linear() * R_BO;
  return X;
}

// The recorder never makes a live producer wait (a full queue drops the frame); the scripted
// operator has no live deadline, so it waits for room instead and its episodes lose no frame
// (and stay identical per seed) however fast the machine is.
struct Options {
  std::string task = "tabletop_transfer";
  uint32_t seed = 1;
  int episodes = 1;
  std::string output_dir = "synth_episodes";
  double speed = 1.0;
  std::vector<std::string> faults;
  int width_px = 640;
  int height_px = 480;
};

int record_episode(const Options& o, uint32_t seed, rec::EpisodeRecorder& recorder) {
  const SynthTask task = o.task == "memory" ? SynthTask::kMemory : SynthTask::kTabletopTransfer;
  const SynthScene s = make_scene(seed);
  const OperatorScript script(task, seed, s.layout);
  const std::set<std::string> faults(o.faults.begin(), o.faults.end());
  std::mt19937 rng(seed * 7919u + 17u);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const cam::SceneRenderer renderer(cam::PinholeIntrinsics::from_hfov(o.width_px, o.height_px, 1.5708));

  rec::EpisodeMeta meta;
  meta.task_prompt = script.prompt();
  meta.start_source = "synth";
  meta.rig.source = "identity (synthetic operator)";
  meta.extra = {{"synth", {{"task", egomi::capture::task_name(task)}, {"seed", seed}, {"faults", o.faults}}}};
  const std::string partial = recorder.start(meta);
  const double end_s = faults.count("cutoff") ? 0.6 * script.duration_s() : script.duration_s();
  std::vector<double> glitch_start_s;
  if (faults.count("tracking_glitch")) glitch_start_s = {0.3 * end_s, 0.7 * end_s};
  const int64_t t0_real_ns = egomi::realtime_ns();
  const int64_t t0_mono_ns = egomi::monotonic_ns();
  double closure_left = 0.0, closure_right = 0.0;
  cv::Mat rgb;
  uint32_t vr_seq = 0, gripper_seq = 0;
  const int frames = static_cast<int>(std::floor(end_s * kCameraFps));
  for (int k = 0; k <= frames; ++k) {
    for (int j = 0; j < kVrPerFrame; ++j) {
      const double t = (k * kVrPerFrame + j) / (kCameraFps * kVrPerFrame);
      const int64_t stamp = t0_real_ns + egomi::s_to_ns(t);
      const OperatorSample op = script.sample(t);
      rec::VrSample v;
      v.stamp_ns = stamp;
      v.display_time_ns = stamp;
      v.seq = vr_seq++;
      v.X_VH = to_sample(op.X_WH);
      v.head_tracked = true;
      v.left.X_VG = to_sample(op.X_WL);
      v.right.X_VG = to_sample(op.X_WR);
      v.left.trigger = static_cast<float>(op.trigger_left);
      v.right.trigger = static_cast<float>(op.trigger_right);
      v.left.tracked = v.right.tracked = true;
      for (double g : glitch_start_s) {
        if (t >= g && t < g + 15.0 / (kCameraFps * kVrPerFrame)) {
          v.right.tracked = false;
          v.right.X_VG.position_m[2] += 0.5;  // what a lost controller reports
        }
      }
      recorder.add_vr(v);
      const double a = 1.0 - std::exp(-1.0 / (kCameraFps * kVrPerFrame) / kGripperLag_s);
      closure_left += a * (op.trigger_left - closure_left);
      closure_right += a * (op.trigger_right - closure_right);
      for (auto [side, c] : {std::pair{rec::Side::kLeft, closure_left}, {rec::Side::kRight, closure_right}}) {
        rec::GripperSample g;
        g.stamp_ns = stamp;
        g.seq = gripper_seq;
        g.closure = static_cast<float>(c);
        g.activated = true;
        recorder.add_gripper(side, g);
      }
      ++gripper_seq;
    }
    const double t = k / kCameraFps;
    const OperatorSample op = script.sample(t);
    const int64_t stamp = t0_real_ns + egomi::s_to_ns(t);
    const std::pair<const char*, Eigen::Isometry3d> cameras[] = {
        {"head", op.X_WH}, {"wrist_left", wrist_camera(op.X_WL)}, {"wrist_right", wrist_camera(op.X_WR)}};
    for (const auto& [name, X_WB] : cameras) {
      if (faults.count("dropped_frames") && u(rng) < 0.05) continue;
      renderer.render(s.scene, optical(X_WB), rgb);
      recorder.wait_for_queue_room(name, 5.0);
      rec::FrameView f;
      f.data = rgb.data;
      f.width_px = rgb.cols;
      f.height_px = rgb.rows;
      f.step_bytes = rgb.step;
      f.format = rec::PixelFormat::kRgb8;
      f.stamp_ns = stamp;
      recorder.add_frame(name, f);
    }
    // Real time divided by speed, against the start (no drift).
    const auto due = t0_mono_ns + egomi::s_to_ns((k + 1) / kCameraFps / o.speed);
    std::this_thread::sleep_for(std::chrono::nanoseconds(std::max<int64_t>(0, due - egomi::monotonic_ns())));
  }
  const rec::StopResult r = recorder.stop();
  if (!r.complete) {
    spdlog::error("synth: episode {} not completed: {}", r.path, r.error);
    return 1;
  }
  std::printf("synth: %s (%s, seed %u, %.1f s%s)\n", r.path.c_str(), egomi::capture::task_name(task), seed, end_s,
              o.faults.empty() ? "" : ", with faults");
  std::fflush(stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Scripted operator: records raw episodes of the paper's tasks with simulated cameras", "egomi_synth");
  Options o;
  app.add_option("--task", o.task, "tabletop_transfer or memory")->check(CLI::IsMember({"tabletop_transfer", "memory"}));
  app.add_option("--seed", o.seed, "seed of the first episode (the next ones use seed+1, ...)");
  app.add_option("--episodes", o.episodes, "how many episodes")->check(CLI::Range(1, 10000));
  app.add_option("--output", o.output_dir, "where the episode folders go");
  app.add_option("--speed", o.speed, "times real time at most (it waits for the encoders)")
      ->check(CLI::Range(0.1, 20.0));
  app.add_option("--fault", o.faults, "dropped_frames, tracking_glitch, cutoff (repeatable)")
      ->check(CLI::IsMember({"dropped_frames", "tracking_glitch", "cutoff"}));
  app.add_option("--width", o.width_px, "camera width (px)")->check(CLI::Range(64, 1280));
  app.add_option("--height", o.height_px, "camera height (px)")->check(CLI::Range(48, 720));
  if (const auto status = egomi::parse_command_line(app, argc, argv)) return *status;
  rec::RecorderOptions ro;
  ro.output_dir = o.output_dir;
  for (const char* name : {"head", "wrist_left", "wrist_right"}) ro.cameras.push_back({name, kCameraFps, o.width_px, o.height_px});
  try {
    rec::EpisodeRecorder recorder(ro);
    for (int i = 0; i < o.episodes; ++i) {
      if (record_episode(o, o.seed + static_cast<uint32_t>(i), recorder) != 0) return 1;
    }
  } catch (const std::exception& e) {
    spdlog::error("synth: {}", e.what());
    return 1;
  }
  return 0;
}
