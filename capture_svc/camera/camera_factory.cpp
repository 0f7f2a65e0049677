// make_camera_source: see camera_factory.hpp.
#include "capture_svc/camera/camera_factory.hpp"

#include "capture_svc/camera/file_camera.hpp"
#include "capture_svc/camera/v4l2_camera.hpp"
#include "capture_svc/camera/zed_split.hpp"

#include <memory>

namespace egomi::camera {

std::unique_ptr<CameraSource> make_camera_source(const CameraConfig& config, PoseProvider pose) {
  switch (config.kind) {
    case SourceKind::kV4l2: return std::make_unique<V4l2Camera>(config.v4l2);
    case SourceKind::kZed:
      return std::make_unique<ZedSplit>(std::make_unique<V4l2Camera>(config.v4l2), *config.zed_mode,
                                        config.zed_eye);
    case SourceKind::kSim: return std::make_unique<SimulatedCamera>(config.sim, std::move(pose));
    case SourceKind::kFile: return std::make_unique<FileCamera>(config.file);
  }
  return nullptr;
}

}  // namespace egomi::camera
