// Recording small raw episodes through EpisodeRecorder and injecting faults into them.
#include "raw_episode_builder.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "capture_svc/recorder/episode_recorder.hpp"
#include "services/math/se3.hpp"

namespace egomi::convert::test {
namespace fs = std::filesystem;
namespace rec = egomi::recorder;

Eigen::Matrix3d horizontal_approach(double yaw_rad) {
  const Eigen::Vector3d z(std::cos(yaw_rad), std::sin(yaw_rad), 0.0);
  const Eigen::Vector3d x(0.0, 0.0, -1.0);
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return R;
}

Motion default_motion(double t) {
  Motion m;
  m.X_VH.translation() = Eigen::Vector3d(0.1 * std::sin(0.5 * t), 0.0, 1.6);
  m.X_VH.linear() = Eigen::AngleAxisd(0.3 * std::sin(0.7 * t), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  m.X_VGl.linear() = horizontal_approach(0.1);
  m.X_VGl.translation() = Eigen::Vector3d(0.4, 0.25 + 0.05 * std::sin(t), 1.0);
  m.X_VGr.linear() = horizontal_approach(-0.1) * Eigen::AngleAxisd(0.2 * t, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  m.X_VGr.translation() = Eigen::Vector3d(0.4 + 0.05 * t, -0.25, 1.0);
  m.trigger_left = 0.5 + 0.5 * std::sin(t);
  m.trigger_right = t / 10.0;
  m.closure_left = 0.4 * t;
  m.closure_right = 0.2;
  return m;
}

namespace {
rec::PoseSample to_sample(const Eigen::Isometry3d& X) {
  const math::PositionQuaternion pq = math::pq_from_pose(X);
  rec::PoseSample s;
  for (int i = 0; i < 3; ++i) s.position_m[static_cast<std::size_t>(i)] = pq.p(i);
  for (int i = 0; i < 4; ++i) s.orientation_xyzw[static_cast<std::size_t>(i)] = pq.q_xyzw(i);
  return s;
}

rec::PoseSample pose_from_json(const nlohmann::json& j) {
  rec::PoseSample s;
  for (std::size_t i = 0; i < 3; ++i) s.position_m[i] = j["position_m"][i];
  for (std::size_t i = 0; i < 4; ++i) s.orientation_xyzw[i] = j["orientation_xyzw"][i];
  return s;
}
}  // namespace

std::string record_episode(const std::string& output_dir, const EpisodeScript& script) {
  rec::RecorderOptions options;
  options.output_dir = output_dir;
  for (const std::string& c : script.cameras) options.cameras.push_back({c, script.camera_fps, script.width_px, script.height_px});
  rec::EpisodeRecorder recorder(options);
  rec::EpisodeMeta meta;
  meta.task_prompt = script.task;
  meta.start_source = "test";
  if (!script.rig_calibration.is_null()) {
    const auto& r = script.rig_calibration;
    meta.rig.X_GF_left = pose_from_json(r["X_GF_left"]);
    meta.rig.X_GF_right = pose_from_json(r["X_GF_right"]);
    meta.rig.X_FT_left = pose_from_json(r["X_FT_left"]);
    meta.rig.X_FT_right = pose_from_json(r["X_FT_right"]);
    meta.rig.X_HC = pose_from_json(r["X_HC"]);
    meta.rig.source = "test";
  } else {
    meta.rig.source = "identity";
  }
  recorder.start(meta);
  const auto motion = script.motion ? script.motion : default_motion;
  const int64_t t0_ns = 1'700'000'000'000'000'000;
  auto stamp = [&](double t) { return t0_ns + static_cast<int64_t>(std::llround(t * 1e9)); };
  const int vr_count = static_cast<int>(std::floor(script.duration_s * script.vr_hz)) + 1;
  uint32_t seq = 0;
  for (int k = 0; k < vr_count; ++k) {
    const double t = script.vr_phase_s + k / script.vr_hz;
    const Motion m = motion(t);
    rec::VrSample v;
    v.stamp_ns = v.display_time_ns = stamp(t);
    v.seq = seq;
    v.X_VH = to_sample(m.X_VH);
    v.left.X_VG = to_sample(m.X_VGl);
    v.right.X_VG = to_sample(m.X_VGr);
    v.head_tracked = v.left.tracked = v.right.tracked = true;
    v.left.trigger = static_cast<float>(m.trigger_left);
    v.right.trigger = static_cast<float>(m.trigger_right);
    recorder.add_vr(v);
    for (auto [side, c] : {std::pair{rec::Side::kLeft, m.closure_left}, {rec::Side::kRight, m.closure_right}}) {
      rec::GripperSample g;
      g.stamp_ns = v.stamp_ns;
      g.seq = seq;
      g.closure = static_cast<float>(c);
      g.activated = true;
      recorder.add_gripper(side, g);
    }
    ++seq;
  }
  const int frames = static_cast<int>(std::floor(script.duration_s * script.camera_fps + 1e-9)) + 1;
  std::vector<uint8_t> rgb(static_cast<std::size_t>(script.width_px * script.height_px * 3));
  for (int k = 0; k < frames; ++k) {
    if (std::find(script.skip_frames.begin(), script.skip_frames.end(), k) != script.skip_frames.end()) continue;
    for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<uint8_t>((i * 7 + static_cast<std::size_t>(k) * 13) & 0xFF);
    for (const std::string& c : script.cameras) {
      if (!recorder.wait_for_queue_room(c, 10.0)) throw std::runtime_error("recorder queue stuck");
      rec::FrameView f;
      f.data = rgb.data();
      f.width_px = script.width_px;
      f.height_px = script.height_px;
      f.step_bytes = static_cast<std::size_t>(script.width_px * 3);
      f.format = rec::PixelFormat::kRgb8;
      f.stamp_ns = stamp(k / script.camera_fps);
      recorder.add_frame(c, f);
    }
  }
  const rec::StopResult r = recorder.stop();
  if (!r.complete) throw std::runtime_error("episode not completed: " + r.error);
  return r.path;
}

void replace_csv_field(const std::string& file, std::size_t data_row, const std::string& column, const std::string& value) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  in.close();
  std::vector<std::string> header;
  std::stringstream hs(lines.at(0));
  for (std::string f; std::getline(hs, f, ',');) header.push_back(f);
  const auto col = static_cast<std::size_t>(std::find(header.begin(), header.end(), column) - header.begin());
  if (col >= header.size()) throw std::runtime_error(file + ": no column " + column);
  std::vector<std::string> fields;
  std::stringstream rs(lines.at(data_row + 1));
  for (std::string f; std::getline(rs, f, ',');) fields.push_back(f);
  fields.at(col) = value;
  std::string joined;
  for (std::size_t i = 0; i < fields.size(); ++i) joined += (i ? "," : "") + fields[i];
  lines[data_row + 1] = joined;
  std::ofstream out(file, std::ios::trunc);
  for (const std::string& l : lines) out << l << "\n";
}

void truncate_file(const std::string& file, double keep_fraction) {
  fs::resize_file(file, static_cast<std::uintmax_t>(static_cast<double>(fs::file_size(file)) * keep_fraction));
}

void edit_meta(const std::string& folder, const std::function<void(nlohmann::json&)>& edit) {
  nlohmann::json m;
  {
    std::ifstream in(folder + "/meta.json");
    m = nlohmann::json::parse(in);
  }
  edit(m);
  std::ofstream(folder + "/meta.json", std::ios::trunc) << m.dump(1) << "\n";
}

}  // namespace egomi::convert::test
