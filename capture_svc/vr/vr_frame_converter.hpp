// Turns one page frame (OpenXR convention, page clock) into the VrFrame message (robot
// convention, host CLOCK_REALTIME): every pose through math::openxr_to_robot (M X M^-1,
// M = [[0,0,-1],[-1,0,0],[0,1,0]]), the thumbstick's y flipped to forward-positive, the
// predicted display time mapped to the host clock with the session's clock offset.
// V in the message is the page's reference space S after the conversion. Pure, thread-safe.
#pragma once

#include <cstdint>

#include <Eigen/Geometry>

#include "capture_svc/vr/vr_protocol.hpp"
#include "egomi_msgs/Vr.h"

namespace egomi::capture {

/// When and how a frame arrived.
struct FrameTiming {
  int64_t stamp_ns = 0;          // host CLOCK_REALTIME when the message was read
  int64_t clock_offset_ns = 0;   // host minus page clock (ns)
  bool offset_measured = false;  // false: no pong yet, offset = stamp_ns - t_sent (one-way delay included)
  uint64_t session = 0;          // the websocket session it came on (1, 2, ... per server)
};

/// An XrPose (OpenXR) as an isometry in the OpenXR frames. Throws math::MathError on a
/// non-finite value or a zero quaternion (the parser has already rejected both).
Eigen::Isometry3d to_isometry(const XrPose& pose);

/// The robot-convention message of `frame`; seq is the caller's counter. Untracked poses
/// are identity with the tracked flag false; a hand absent from the frame is untracked with
/// zero trigger, squeeze, buttons and thumbstick. Throws math::MathError as to_isometry.
msg::VrFrame to_vr_frame(const PageFrame& frame, const FrameTiming& timing, uint32_t seq);

}  // namespace egomi::capture
