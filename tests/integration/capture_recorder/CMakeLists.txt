# capture_svc/recorder as processes: a recorder killed with SIGKILL mid-episode (earlier
# episodes intact, the killed one recognisable and salvageable), and the service over DDS
# started and stopped by egomi_record and by a controller button.
add_executable(egomi_recorder_crash_helper crash_helper.cpp)
target_link_libraries(egomi_recorder_crash_helper PRIVATE egomi_recorder)
egomi_warnings(egomi_recorder_crash_helper)

egomi_add_test(NAME capture_recorder_crash_test SOURCES recorder_crash_test.cpp
  LIBS egomi_recorder egomi_test_support LABEL integration TIMEOUT 120)
add_dependencies(capture_recorder_crash_test egomi_recorder_crash_helper)

egomi_add_test(NAME capture_recorder_service_test SOURCES recorder_service_test.cpp
  LIBS egomi_recorder egomi_test_support LABEL integration TIMEOUT 180 LOCK dev_shm)
add_dependencies(capture_recorder_service_test egomi_recorder_svc egomi_record)
