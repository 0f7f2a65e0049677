# Configuration of `./egomi demo` (issue 2 stage: a synthetic state source and a monitor).
common:
  dds:
    participant_profile: egomi.localhost
    topic_prefix: egomi/
    health_period_s: 1.0

demo_source:
  rate_hz: 25.0
  period_s: 4.0
  hand_radius_m: 0.08
  head_pan_amplitude_rad: 0.5
  rot6d_layout: columns

topic_echo: {}
