# capture_svc/recorder: writers and their fault seam (injected ENOSPC, /dev/full), stream
# layouts, the H.264/MP4 encoder read back through libavformat, whole episodes in-process
# (partial -> complete, drops, rejects, ENOSPC), and the start/stop control.
egomi_add_test(NAME capture_recorder_writer_test SOURCES file_writer_test.cpp stream_rows_test.cpp
  LIBS egomi_recorder LABEL unit)
egomi_add_test(NAME capture_recorder_encoder_test SOURCES video_encoder_test.cpp
  LIBS egomi_recorder LABEL unit TIMEOUT 120)
egomi_add_test(NAME capture_recorder_episode_test SOURCES episode_recorder_test.cpp
  LIBS egomi_recorder LABEL unit TIMEOUT 180)
egomi_add_test(NAME capture_recorder_control_test SOURCES control_test.cpp
  LIBS egomi_recorder_control LABEL unit)
