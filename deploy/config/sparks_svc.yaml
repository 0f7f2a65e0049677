# sparks_svc: the SPARKS keyframe memory (docs/sparks.md). egomi_sparks_svc reads section
# sparks_svc; ./egomi sparks index --config deploy/config/sparks_svc.yaml reads the same
# `selection`, so a dataset is indexed with the parameters the robot runs.
common:
  dds:
    participant_profile: egomi.localhost
    topic_prefix: egomi/
    health_period_s: 1.0

sparks_svc:
  selection:
    lookback_L: 100            # steps (head frames, 30 Hz): 3.3 s of candidates
    keyframes_K: 4             # FIFO memory size (<= 8, idl/Sparks.idl)
    fov_deg: 90                # head camera horizontal FOV (capture_svc's simulated head: 90)
    alpha: 0.25                # angular diversity threshold alpha * FOV = 22.5 deg
    delta_m: 0.10              # translational diversity threshold
    w_novelty: 1.0             # phi: viewpoint novelty
    w_recency: 0.5             # psi: recency
    w_smoothness: 0.5          # rho: motion smoothness
    smoothness_scale_rad: 0.02 # rho = exp(-omega / 0.02 rad per step) (0.6 rad/s at 30 Hz)
  rot6d_layout: columns        # of state/ee
  keyframe_max_width_px: 320   # keyframes fit 320x240 (1280x720 -> 320x180)
  keyframe_max_height_px: 240
  max_pose_skew_s: 0.02        # a frame takes the state/ee sample nearest its stamp
  rate_hz: 30                  # head camera rate (health loop target)
