# capture_svc/lerobot_video: LeRobot sampling and stats, remux and AV1/H.264 encode of
# recorder-made source videos (frames recognised by their block pattern), the read-back check.
egomi_add_test(NAME capture_lerobot_video_test
  SOURCES image_stats_test.cpp dataset_video_test.cpp video_check_test.cpp
  LIBS egomi_lerobot_video egomi_recorder LABEL unit TIMEOUT 180)
