# capture_svc on the collection rig: cameras, the WebXR pose server with drive-by-wire, and the
# recorder (docs/capture_svc.md). Each executable reads its own section:
#   egomi_camera_svc   --config deploy/config/capture_svc.yaml   (section camera_svc)
#   egomi_vr_svc       --config deploy/config/capture_svc.yaml   (section capture_vr)
#   egomi_recorder_svc --config deploy/config/capture_svc.yaml   (section recorder)
#   egomi_convert RAW DATASET --config deploy/config/capture_svc.yaml   (section convert)
# As shipped the cameras are simulated (they follow state/ee); on the rig set the head to
# `source: zed` and the wrists to `source: v4l2` with their /dev/video* devices.
common:
  dds:
    participant_profile: egomi.localhost
    topic_prefix: egomi/
    health_period_s: 1.0

camera_svc:
  cameras:
    head: {source: sim, width: 1280, height: 720, fps: 30}
    wrist_left: {source: sim, width: 640, height: 480, fps: 30}
    wrist_right: {source: sim, width: 640, height: 480, fps: 30}

capture_vr:
  https: {enabled: true, host: 0.0.0.0, port: 8443}   # the headset over Wi-Fi
  http: {enabled: true, port: 8080}                    # 127.0.0.1 only, for adb reverse
  drive_by_wire: {enabled: true, rate_hz: 60}

recorder:
  output_dir: episodes
  button: {enabled: true, hand: right, index: 4, debounce_s: 0.5}

# ./egomi convert (docs/convert.md): the dataset grid, output codec and validation thresholds.
convert:
  fps: 30
  rot6d_layout: columns
  codec: av1              # libsvtav1 crf 30 g 2 (LeRobot's default); h264 for faster encoding
  allow_remux: true       # with codec h264: copy the recorded stream when every camera frame is on the grid
  validation:
    max_frame_gap_periods: 1.5
    max_fps_deviation: 0.02
    max_pose_gap_s: 0.1
    max_gripper_gap_s: 0.1
    max_step_translation_m: 0.05
    max_step_rotation_rad: 0.35
    min_length_s: 2.0
    max_length_s: 1000.0
  sparks:                 # the observation.sparks_keyframes column (docs/sparks.md)
    lookback_L: 100
    keyframes_K: 4
