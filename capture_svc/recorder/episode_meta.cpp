// Episode metadata: software version and JSON of poses and the rig calibration.
#include "capture_svc/recorder/episode_meta.hpp"

#ifndef EGOMI_SOFTWARE_VERSION
#error "EGOMI_SOFTWARE_VERSION must be defined by the build (the CMake project version)"
#endif

namespace egomi::recorder {

const char* software_version() { return EGOMI_SOFTWARE_VERSION; }

nlohmann::json pose_to_json(const PoseSample& X) {
  return {{"position_m", X.position_m}, {"orientation_xyzw", X.orientation_xyzw}};
}

nlohmann::json rig_to_json(const RigCalibration& rig) {
  return {{"X_GF_left", pose_to_json(rig.X_GF_left)},   {"X_GF_right", pose_to_json(rig.X_GF_right)},
          {"X_FT_left", pose_to_json(rig.X_FT_left)},   {"X_FT_right", pose_to_json(rig.X_FT_right)},
          {"X_HC", pose_to_json(rig.X_HC)},             {"source", rig.source}};
}

}  // namespace egomi::recorder
