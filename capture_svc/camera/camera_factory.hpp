// make_camera_source: the CameraSource a CameraConfig describes (V4l2Camera, ZedSplit over a
// V4l2Camera at the mode's side-by-side size, SimulatedCamera, FileCamera). Opens nothing.
// `pose` feeds a simulated camera (ignored by the other kinds); it may be empty.
#pragma once

#include <memory>

#include "capture_svc/camera/camera_config.hpp"
#include "capture_svc/camera/camera_source.hpp"
#include "capture_svc/camera/simulated_camera.hpp"

namespace egomi::camera {

std::unique_ptr<CameraSource> make_camera_source(const CameraConfig& config, PoseProvider pose);

}  // namespace egomi::camera
