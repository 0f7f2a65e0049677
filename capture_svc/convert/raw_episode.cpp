// Reading a raw episode folder (docs/raw_episode.md) into RawEpisode.
#include "capture_svc/convert/raw_episode.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "capture_svc/convert/csv_reader.hpp"
#include "services/math/se3.hpp"

namespace egomi::convert {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr std::string_view kPartialSuffix = ".partial";

std::vector<std::string> pose_columns(const std::string& p) {
  std::vector<std::string> c;
  for (const char* s : {"px_m", "py_m", "pz_m", "qx", "qy", "qz", "qw"}) c.push_back(p + "_" + s);
  return c;
}

// Reads a pose's seven columns starting at `first` (px py pz qx qy qz qw); the quaternion is
// kept as written (not normalised) so that validation sees what was recorded.
void read_pose(const CsvTable& t, std::size_t r, std::size_t first, Eigen::Vector3d& p, Eigen::Quaterniond& q) {
  p = {t.number(r, first), t.number(r, first + 1), t.number(r, first + 2)};
  q = Eigen::Quaterniond(t.number(r, first + 6), t.number(r, first + 3), t.number(r, first + 4), t.number(r, first + 5));
}

Eigen::Isometry3d pose_from_json(const json& j) {
  const auto p = j.at("position_m").get<std::vector<double>>();
  const auto q = j.at("orientation_xyzw").get<std::vector<double>>();
  if (p.size() != 3 || q.size() != 4) throw std::invalid_argument("pose needs 3 position and 4 quaternion values");
  return math::pose_from_pq(Eigen::Vector3d(p[0], p[1], p[2]), Eigen::Vector4d(q[0], q[1], q[2], q[3]));
}

std::string read_vr(const std::string& file, std::vector<VrRow>& out) {
  std::vector<std::string> req = {"stamp_ns", "head_tracked", "left_tracked", "right_tracked", "left_trigger",
                                  "right_trigger"};
  for (const char* p : {"head", "left", "right"}) {
    for (auto& c : pose_columns(p)) req.push_back(c);
  }
  CsvReadResult r = read_csv(file, req);
  if (!r.table) return r.error;
  const CsvTable& t = *r.table;
  const std::size_t stamp = *t.column("stamp_ns"), ht = *t.column("head_tracked"), lt = *t.column("left_tracked"),
                    rt = *t.column("right_tracked"), ltr = *t.column("left_trigger"), rtr = *t.column("right_trigger"),
                    head = *t.column("head_px_m"), left = *t.column("left_px_m"), right = *t.column("right_px_m");
  out.resize(t.rows());
  for (std::size_t i = 0; i < t.rows(); ++i) {
    VrRow& v = out[i];
    v.stamp_ns = t.integer(i, stamp);
    v.head_tracked = t.number(i, ht) != 0.0;
    v.left_tracked = t.number(i, lt) != 0.0;
    v.right_tracked = t.number(i, rt) != 0.0;
    read_pose(t, i, head, v.p_VH, v.q_VH);
    read_pose(t, i, left, v.p_VGl, v.q_VGl);
    read_pose(t, i, right, v.p_VGr, v.q_VGr);
    v.trigger_left = t.number(i, ltr);
    v.trigger_right = t.number(i, rtr);
  }
  std::stable_sort(out.begin(), out.end(), [](const VrRow& a, const VrRow& b) { return a.stamp_ns < b.stamp_ns; });
  return {};
}

std::string read_gripper(const std::string& file, std::vector<GripperRow>& out) {
  CsvReadResult r = read_csv(file, {"stamp_ns", "closure"});
  if (!r.table) return r.error;
  const CsvTable& t = *r.table;
  const std::size_t stamp = *t.column("stamp_ns"), closure = *t.column("closure");
  out.resize(t.rows());
  for (std::size_t i = 0; i < t.rows(); ++i) out[i] = {t.integer(i, stamp), t.number(i, closure)};
  std::stable_sort(out.begin(), out.end(), [](const GripperRow& a, const GripperRow& b) { return a.stamp_ns < b.stamp_ns; });
  return {};
}

std::string read_frames(const std::string& file, std::vector<int64_t>& out) {
  CsvReadResult r = read_csv(file, {"frame_index", "stamp_ns"});
  if (!r.table) return r.error;
  const CsvTable& t = *r.table;
  const std::size_t index = *t.column("frame_index"), stamp = *t.column("stamp_ns");
  out.resize(t.rows());
  for (std::size_t i = 0; i < t.rows(); ++i) {
    if (t.integer(i, index) != static_cast<int64_t>(i)) {
      return file + ": line " + std::to_string(i + 2) + ": frame_index " + std::to_string(t.integer(i, index)) +
             ", expected " + std::to_string(i);
    }
    out[i] = t.integer(i, stamp);
  }
  return {};
}

std::string read_meta(const std::string& folder, RawEpisode& e) {
  const std::string file = folder + "/meta.json";
  std::ifstream in(file);
  if (!in) return file + ": cannot open";
  json m;
  try {
    m = json::parse(in);
    e.format_version = m.at("format_version").get<int>();
    if (m.value("format", std::string()) != "egomi-raw-episode") return file + ": format is not egomi-raw-episode";
    if (e.format_version != 1) return file + ": format_version " + std::to_string(e.format_version) + " (this converter reads 1)";
    e.complete = m.value("complete", false);
    e.task_prompt = m.value("task_prompt", std::string());
    e.software_version = m.value("software_version", std::string());
    const json& rig = m.at("rig_calibration");
    e.rig.X_GF_left = pose_from_json(rig.at("X_GF_left"));
    e.rig.X_GF_right = pose_from_json(rig.at("X_GF_right"));
    e.rig.X_FT_left = pose_from_json(rig.at("X_FT_left"));
    e.rig.X_FT_right = pose_from_json(rig.at("X_FT_right"));
    e.rig.X_HC = pose_from_json(rig.at("X_HC"));
    e.rig_source = rig.value("source", std::string());
    for (const json& c : m.at("cameras")) {
      RawCamera cam;
      cam.name = c.at("name").get<std::string>();
      if (c.contains("file") && c["file"].is_string()) cam.video_path = folder + "/" + c["file"].get<std::string>();
      cam.fps = c.at("fps").get<double>();
      cam.width_px = c.value("width_px", 0);
      cam.height_px = c.value("height_px", 0);
      cam.frames_dropped = c.value("frames_dropped", int64_t{0});
      const std::string frames = folder + "/" + c.value("frames_file", "cameras/" + cam.name + ".frames.csv");
      if (fs::exists(frames)) {
        if (std::string err = read_frames(frames, cam.stamp_ns); !err.empty()) return err;
      }
      e.cameras.push_back(std::move(cam));
    }
  } catch (const std::exception& ex) {
    return file + ": " + ex.what();
  }
  return {};
}

}  // namespace

ReadResult read_raw_episode(const std::string& folder) {
  ReadResult r;
  RawEpisode e;
  e.path = folder;
  e.name = fs::path(folder).filename().string();
  if (e.name.size() > kPartialSuffix.size() && e.name.ends_with(kPartialSuffix)) {
    e.partial = true;
    e.name.resize(e.name.size() - kPartialSuffix.size());
  }
  std::string err = read_meta(folder, e);
  if (err.empty()) err = read_vr(folder + "/streams/vr.csv", e.vr);
  if (err.empty()) err = read_gripper(folder + "/streams/gripper_left.csv", e.gripper_left);
  if (err.empty()) err = read_gripper(folder + "/streams/gripper_right.csv", e.gripper_right);
  if (!err.empty()) {
    r.error = err;
    return r;
  }
  r.episode = std::move(e);
  return r;
}

std::vector<std::string> discover_raw_episodes(const std::string& raw_dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(raw_dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_directory() && name.starts_with("episode_")) out.push_back(entry.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace egomi::convert
