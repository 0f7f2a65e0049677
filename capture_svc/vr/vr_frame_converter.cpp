// Page frame -> VrFrame: see vr_frame_converter.hpp.
#include "capture_svc/vr/vr_frame_converter.hpp"

#include <cmath>

#include "services/math/se3.hpp"
#include "services/math/vr_alignment.hpp"

namespace egomi::capture {
namespace {

msg::Pose to_msg(const Eigen::Isometry3d& X) {
  const math::PositionQuaternion pq = math::pq_from_pose(X);
  msg::Pose pose;
  pose.position_m().x(pq.p.x());
  pose.position_m().y(pq.p.y());
  pose.position_m().z(pq.p.z());
  pose.orientation().x(pq.q_xyzw[0]);
  pose.orientation().y(pq.q_xyzw[1]);
  pose.orientation().z(pq.q_xyzw[2]);
  pose.orientation().w(pq.q_xyzw[3]);
  return pose;
}

msg::Pose robot_pose(const XrPose& pose) { return to_msg(math::openxr_to_robot(to_isometry(pose))); }

void fill(msg::VrController& out, const std::optional<XrController>& in) {
  out.X_VG(to_msg(Eigen::Isometry3d::Identity()));
  out.tracked(false);
  if (!in) return;
  out.tracked(in->tracked);
  if (in->tracked) out.X_VG(robot_pose(in->X_SG));
  if (in->has_gamepad) {
    out.trigger(static_cast<float>(in->trigger));
    out.squeeze(static_cast<float>(in->squeeze));
    out.buttons(in->buttons);
    out.thumbstick()[0] = static_cast<float>(in->thumbstick[0]);
    out.thumbstick()[1] = static_cast<float>(-in->thumbstick[1]);  // WebXR y is down/back
  }
}

}  // namespace

Eigen::Isometry3d to_isometry(const XrPose& pose) {
  return math::pose_from_pq(Eigen::Vector3d(pose.p[0], pose.p[1], pose.p[2]),
                            Eigen::Vector4d(pose.q[0], pose.q[1], pose.q[2], pose.q[3]));
}

msg::VrFrame to_vr_frame(const PageFrame& frame, const FrameTiming& timing, uint32_t seq) {
  msg::VrFrame m;
  m.stamp_ns(timing.stamp_ns);
  m.display_time_ns(std::llround(frame.t_display_ms * 1e6) + timing.clock_offset_ns);
  m.clock_offset_ns(timing.clock_offset_ns);
  m.seq(seq);
  m.head_tracked(frame.head_tracked);
  m.X_VH(frame.head_tracked ? robot_pose(frame.X_SH) : to_msg(Eigen::Isometry3d::Identity()));
  fill(m.left(), frame.left);
  fill(m.right(), frame.right);
  return m;
}

}  // namespace egomi::capture
