// Validation, resampling and the base-frame transforms of one episode (episode_plan.hpp).
#include "capture_svc/convert/episode_plan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "capture_svc/convert/pose_track.hpp"
#include "capture_svc/convert/video_index.hpp"
#include "services/math/ee_vector.hpp"
#include "services/math/math_error.hpp"

namespace egomi::convert {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

double ns_to_s(int64_t ns) { return static_cast<double>(ns) * 1e-9; }

struct Checker {
  Reasons reasons;
  int64_t origin_ns = 0;  // the episode's first sample, for at_s

  void add(std::string code, std::string where, std::string message, double value = kNan, double limit = kNan,
           std::string unit = {}, int64_t at_ns = 0) {
    Reason r;
    r.code = std::move(code);
    r.where = std::move(where);
    r.message = (r.where.empty() ? std::string() : r.where + ": ") + message;
    r.value = value;
    r.limit = limit;
    r.unit = std::move(unit);
    r.at_s = at_ns != 0 ? ns_to_s(at_ns - origin_ns) : kNan;
    reasons.push_back(std::move(r));
  }
};

bool finite(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  return p.allFinite() && q.coeffs().allFinite();
}

struct Tracks {
  PoseTrack head, left, right;
  std::vector<int64_t> vr_stamp_ns;
  std::vector<double> trigger_left, trigger_right;
  std::vector<int64_t> grip_left_ns, grip_right_ns;
  std::vector<double> grip_left, grip_right;
};

// VR rows to tracks; non-finite values and bad quaternions are reasons.
void build_tracks(const RawEpisode& raw, const ValidationSettings& v, Checker& c, Tracks& t) {
  int64_t non_finite = 0, first_non_finite = 0, bad_q = 0, first_bad_q = 0;
  double worst_q = 0.0;
  for (const VrRow& r : raw.vr) {
    const bool tracked[3] = {r.head_tracked, r.left_tracked, r.right_tracked};
    const Eigen::Vector3d* p[3] = {&r.p_VH, &r.p_VGl, &r.p_VGr};
    const Eigen::Quaterniond* q[3] = {&r.q_VH, &r.q_VGl, &r.q_VGr};
    PoseTrack* track[3] = {&t.head, &t.left, &t.right};
    bool row_ok = std::isfinite(r.trigger_left) && std::isfinite(r.trigger_right);
    for (int b = 0; b < 3; ++b) {
      if (!tracked[b]) continue;
      if (!finite(*p[b], *q[b])) {
        row_ok = false;
        continue;
      }
      const double err = std::abs(q[b]->norm() - 1.0);
      if (err > v.max_quaternion_norm_error) {
        if (bad_q++ == 0) first_bad_q = r.stamp_ns;
        worst_q = std::max(worst_q, err);
        continue;
      }
      track[b]->add(r.stamp_ns, *p[b], *q[b]);
    }
    if (!row_ok) {
      if (non_finite++ == 0) first_non_finite = r.stamp_ns;
      continue;
    }
    t.vr_stamp_ns.push_back(r.stamp_ns);
    t.trigger_left.push_back(r.trigger_left);
    t.trigger_right.push_back(r.trigger_right);
  }
  if (non_finite > 0) {
    c.add("non_finite", "vr", std::to_string(non_finite) + " rows with NaN or infinite poses or triggers",
          static_cast<double>(non_finite), 0.0, "rows", first_non_finite);
  }
  if (bad_q > 0) {
    c.add("bad_quaternion", "vr",
          std::to_string(bad_q) + " tracked poses whose quaternion norm is off by up to " + fmt(worst_q), worst_q,
          v.max_quaternion_norm_error, "", first_bad_q);
  }
  auto grips = [&](const std::vector<GripperRow>& rows, const char* name, std::vector<int64_t>& ns,
                   std::vector<double>& val) {
    int64_t bad = 0, first = 0;
    for (const GripperRow& g : rows) {
      if (!std::isfinite(g.closure)) {
        if (bad++ == 0) first = g.stamp_ns;
        continue;
      }
      ns.push_back(g.stamp_ns);
      val.push_back(g.closure);
    }
    if (bad > 0) {
      c.add("non_finite", name, std::to_string(bad) + " rows with a NaN or infinite closure", static_cast<double>(bad),
            0.0, "rows", first);
    }
  };
  grips(raw.gripper_left, "gripper_left", t.grip_left_ns, t.grip_left);
  grips(raw.gripper_right, "gripper_right", t.grip_right_ns, t.grip_right);
}

double median_interval_s(const std::vector<int64_t>& stamps) {
  std::vector<int64_t> d;
  d.reserve(stamps.size());
  for (std::size_t i = 1; i < stamps.size(); ++i) d.push_back(stamps[i] - stamps[i - 1]);
  if (d.empty()) return kNan;
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return ns_to_s(d[d.size() / 2]);
}

// Camera checks that need no grid: the video opens, one packet per frames.csv row, stamps
// increase, no gap over the limit, the measured rate matches the metadata.
void check_camera(const RawCamera& cam, const ValidationSettings& v, Checker& c, CameraPlan& plan) {
  plan.name = cam.name;
  plan.video_path = cam.video_path;
  plan.width_px = cam.width_px;
  plan.height_px = cam.height_px;
  plan.source_frames = static_cast<int64_t>(cam.stamp_ns.size());
  if (cam.video_path.empty() || cam.stamp_ns.empty()) {
    c.add("video_missing", cam.name, "no video or no frames recorded");
    return;
  }
  const VideoIndex index = index_video(cam.video_path);
  if (!index.ok) {
    c.add("video_undecodable", cam.name, index.error);
    return;
  }
  const auto rows = static_cast<int64_t>(cam.stamp_ns.size());
  if (index.packets < rows) {
    c.add("video_truncated", cam.name,
          "the video holds " + std::to_string(index.packets) + " frames, frames.csv " + std::to_string(rows) +
              (index.read_error ? " (the file ends in a damaged fragment)" : ""),
          static_cast<double>(index.packets), static_cast<double>(rows), "frames");
  } else if (index.packets > rows) {
    c.add("frame_count_mismatch", cam.name,
          "the video holds " + std::to_string(index.packets) + " frames, frames.csv only " + std::to_string(rows),
          static_cast<double>(index.packets), static_cast<double>(rows), "frames");
  } else if (index.read_error) {
    c.add("video_truncated", cam.name, "the file ends in a damaged fragment");
  }
  if (cam.fps <= 0.0) {
    c.add("fps_mismatch", cam.name, "meta.json gives no frame rate");
    return;
  }
  const double period_s = 1.0 / cam.fps;
  double max_gap = 0.0;
  int64_t gap_at = 0;
  for (std::size_t i = 1; i < cam.stamp_ns.size(); ++i) {
    const double gap = ns_to_s(cam.stamp_ns[i] - cam.stamp_ns[i - 1]);
    if (gap <= 0.0) {
      c.add("frame_order", cam.name,
            "frame " + std::to_string(i) + " is stamped " + fmt(-gap) + " s before or with frame " + std::to_string(i - 1),
            gap, 0.0, "s", cam.stamp_ns[i]);
      return;
    }
    if (gap > max_gap) {
      max_gap = gap;
      gap_at = cam.stamp_ns[i];
    }
  }
  plan.max_gap_s = max_gap;
  const double gap_limit = v.max_frame_gap_periods * period_s;
  if (max_gap > gap_limit) {
    c.add("frame_gap", cam.name, fmt(max_gap) + " s between two frames (limit " + fmt(gap_limit) + " s, " +
                                     fmt(v.max_frame_gap_periods) + " periods); " +
                                     std::to_string(cam.frames_dropped) + " frames dropped by the recorder",
          max_gap, gap_limit, "s", gap_at);
  }
  const double median = median_interval_s(cam.stamp_ns);
  if (std::isfinite(median) && median > 0.0) {
    plan.measured_fps = 1.0 / median;
    const double dev = std::abs(plan.measured_fps / cam.fps - 1.0);
    if (dev > v.max_fps_deviation) {
      c.add("fps_mismatch", cam.name,
            "frames arrive at " + fmt(plan.measured_fps) + " fps, meta.json says " + fmt(cam.fps) + " fps",
            plan.measured_fps, cam.fps, "fps");
    }
  }
}

// Nearest frame per grid step; stamps increase (checked before).
void map_frames(const std::vector<int64_t>& stamps, int64_t t0_ns, int fps, std::size_t n, CameraPlan& plan) {
  plan.source_frame_of_row.resize(n);
  std::size_t j = 0;
  double max_off = 0.0;
  bool identity = n == stamps.size();
  for (std::size_t i = 0; i < n; ++i) {
    const int64_t t = t0_ns + static_cast<int64_t>(std::llround(static_cast<double>(i) * 1e9 / fps));
    while (j + 1 < stamps.size() && std::llabs(stamps[j + 1] - t) <= std::llabs(stamps[j] - t)) ++j;
    plan.source_frame_of_row[i] = static_cast<int64_t>(j);
    max_off = std::max(max_off, std::abs(ns_to_s(stamps[j] - t)));
    if (j != i) identity = false;
  }
  plan.identity = identity;
  plan.max_offset_s = max_off;
}

Row29 to_row(const math::EeVector& v) {
  Row29 r{};
  for (int i = 0; i < math::kEeDim; ++i) r[static_cast<std::size_t>(i)] = static_cast<float>(v(i));
  return r;
}

}  // namespace

PlanResult plan_episode(const RawEpisode& raw, const ConvertSettings& settings) {
  PlanResult result;
  Checker c;
  const ValidationSettings& v = settings.validation;
  if (raw.partial) {
    c.add("partial", "", "the folder still has its .partial name (recording crashed or was stopped by an I/O error)");
  } else if (!raw.complete) {
    c.add("not_complete", "", "meta.json says complete: false");
  }
  if (!c.reasons.empty()) {
    result.reasons = std::move(c.reasons);
    return result;
  }
  if (!raw.vr.empty()) c.origin_ns = raw.vr.front().stamp_ns;

  EpisodePlan plan;
  plan.name = raw.name;
  plan.task = raw.task_prompt;
  plan.fps = settings.fps;
  for (const RawCamera& cam : raw.cameras) {
    CameraPlan cp;
    check_camera(cam, v, c, cp);
    plan.cameras.push_back(std::move(cp));
  }
  if (raw.cameras.empty()) c.add("video_missing", "", "meta.json lists no camera");

  Tracks t;
  build_tracks(raw, v, c, t);
  const std::pair<const char*, const PoseTrack*> bodies[] = {{"head", &t.head}, {"left", &t.left}, {"right", &t.right}};
  for (const auto& [name, track] : bodies) {
    if (track->empty()) c.add("tracking_lost", name, "never tracked");
  }
  if (t.vr_stamp_ns.empty()) c.add("pose_gap", "vr", "no usable VR rows");
  if (t.grip_left.empty()) c.add("gripper_missing", "gripper_left", "no measured gripper rows");
  if (t.grip_right.empty()) c.add("gripper_missing", "gripper_right", "no measured gripper rows");
  if (!c.reasons.empty()) {
    result.reasons = std::move(c.reasons);
    return result;
  }

  // The time every stream covers.
  int64_t first = std::max({t.head.first_ns(), t.left.first_ns(), t.right.first_ns(), t.vr_stamp_ns.front(),
                            t.grip_left_ns.front(), t.grip_right_ns.front()});
  int64_t last = std::min({t.head.last_ns(), t.left.last_ns(), t.right.last_ns(), t.vr_stamp_ns.back(),
                           t.grip_left_ns.back(), t.grip_right_ns.back()});
  int64_t recorded_first = t.vr_stamp_ns.front(), recorded_last = t.vr_stamp_ns.back();
  for (const RawCamera& cam : raw.cameras) {
    first = std::max(first, cam.stamp_ns.front());
    last = std::min(last, cam.stamp_ns.back());
    recorded_first = std::min(recorded_first, cam.stamp_ns.front());
    recorded_last = std::max(recorded_last, cam.stamp_ns.back());
  }
  const double length_s = ns_to_s(last - first);
  if (last <= first) {
    c.add("no_overlap", "", "the streams share no common time range");
    result.reasons = std::move(c.reasons);
    return result;
  }
  if (length_s < v.min_length_s) {
    c.add("too_short", "", fmt(length_s) + " s where all streams overlap (minimum " + fmt(v.min_length_s) + " s)",
          length_s, v.min_length_s, "s");
  }
  if (length_s > v.max_length_s) {
    c.add("too_long", "", fmt(length_s) + " s (maximum " + fmt(v.max_length_s) + " s)", length_s, v.max_length_s, "s");
  }
  for (const auto& [name, track] : bodies) {
    const PoseTrack::Step gap = track->max_gap(first, last);
    if (gap.value > v.max_pose_gap_s) {
      c.add("tracking_lost", name, "not tracked for " + fmt(gap.value) + " s (limit " + fmt(v.max_pose_gap_s) + " s)",
            gap.value, v.max_pose_gap_s, "s", gap.at_ns);
    }
    const PoseTrack::Step dp = track->max_translation_step(first, last);
    if (dp.value > v.max_step_translation_m) {
      c.add("pose_jump_translation", name,
            "moved " + fmt(dp.value) + " m between two samples (limit " + fmt(v.max_step_translation_m) + " m)",
            dp.value, v.max_step_translation_m, "m", dp.at_ns);
    }
    const PoseTrack::Step dr = track->max_rotation_step(first, last);
    if (dr.value > v.max_step_rotation_rad) {
      c.add("pose_jump_rotation", name,
            "turned " + fmt(dr.value) + " rad between two samples (limit " + fmt(v.max_step_rotation_rad) + " rad)",
            dr.value, v.max_step_rotation_rad, "rad", dr.at_ns);
    }
  }
  auto stream_gap = [&](const std::vector<int64_t>& ns, const char* name, double limit, const char* code) {
    double worst = 0.0;
    int64_t at = 0;
    for (std::size_t i = 1; i < ns.size(); ++i) {
      if (ns[i] < first || ns[i - 1] > last) continue;
      const double g = ns_to_s(ns[i] - ns[i - 1]);
      if (g > worst) {
        worst = g;
        at = ns[i];
      }
    }
    if (worst > limit) {
      c.add(code, name, fmt(worst) + " s without a sample (limit " + fmt(limit) + " s)", worst, limit, "s", at);
    }
  };
  stream_gap(t.vr_stamp_ns, "vr", v.max_pose_gap_s, "pose_gap");
  stream_gap(t.grip_left_ns, "gripper_left", v.max_gripper_gap_s, "gripper_gap");
  stream_gap(t.grip_right_ns, "gripper_right", v.max_gripper_gap_s, "gripper_gap");
  if (!c.reasons.empty()) {
    result.reasons = std::move(c.reasons);
    return result;
  }

  // The grid: t_i = first + i / fps, as many steps as fit.
  const auto n = static_cast<std::size_t>(std::floor(length_s * settings.fps + 1e-6)) + 1;
  plan.t0_ns = first;
  plan.trimmed_start_s = ns_to_s(first - recorded_first);
  plan.trimmed_end_s = ns_to_s(recorded_last - last);
  for (std::size_t k = 0; k < raw.cameras.size(); ++k) {
    map_frames(raw.cameras[k].stamp_ns, first, settings.fps, n, plan.cameras[k]);
  }

  const math::RigCalibration& rig = raw.rig;
  std::size_t hh = 0, hl = 0, hr = 0, ht = 0, hgl = 0, hgr = 0;
  plan.state.reserve(n);
  plan.action.reserve(n);
  try {
    for (std::size_t i = 0; i < n; ++i) {
      const int64_t ti = first + static_cast<int64_t>(std::llround(static_cast<double>(i) * 1e9 / settings.fps));
      const Eigen::Isometry3d X_VH = t.head.sample(ti, hh);
      const Eigen::Isometry3d X_VGl = t.left.sample(ti, hl);
      const Eigen::Isometry3d X_VGr = t.right.sample(ti, hr);
      if (i == 0) {
        const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
        plan.alignment = math::compute_vr_alignment_details(math::tcp_in_base(I, X_VGl, rig, math::Hand::kLeft),
                                                            math::tcp_in_base(I, X_VGr, rig, math::Hand::kRight), X_VH);
      }
      const Eigen::Isometry3d& X_BV = plan.alignment.X_BV;
      math::EeSample s;
      s.X_WL = math::tcp_in_base(X_BV, X_VGl, rig, math::Hand::kLeft);
      s.X_WR = math::tcp_in_base(X_BV, X_VGr, rig, math::Hand::kRight);
      s.X_WH = math::head_camera_in_base(X_BV, X_VH, rig.X_HC);
      s.grip_left = interpolate(t.grip_left_ns, t.grip_left, ti, hgl);
      s.grip_right = interpolate(t.grip_right_ns, t.grip_right, ti, hgr);
      plan.state.push_back(to_row(math::pack_ee(s, settings.rot6d_layout)));
      std::size_t h2 = ht;
      s.grip_left = math::closure_from_trigger(interpolate(t.vr_stamp_ns, t.trigger_left, ti, ht), settings.trigger_dead_band);
      s.grip_right = math::closure_from_trigger(interpolate(t.vr_stamp_ns, t.trigger_right, ti, h2), settings.trigger_dead_band);
      plan.action.push_back(to_row(math::pack_ee(s, settings.rot6d_layout)));
    }
  } catch (const math::MathError& e) {
    c.add("alignment_failed", "", e.what());
    result.reasons = std::move(c.reasons);
    return result;
  }
  result.plan = std::move(plan);
  return result;
}

}  // namespace egomi::convert
