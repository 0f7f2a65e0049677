# DDS loopback integration tests: real processes, localhost-only profile, a domain id
# leased per test. They share /dev/shm accounting, hence the resource lock.
egomi_add_test(NAME dds_loopback_test SOURCES dds_loopback_test.cpp
  LIBS egomi_test_support LABEL integration TIMEOUT 120 LOCK dev_shm)
egomi_add_test(NAME service_main_test SOURCES service_main_test.cpp
  LIBS egomi_test_support LABEL integration TIMEOUT 60 LOCK dev_shm)
add_dependencies(dds_loopback_test egomi_test_peer)
add_dependencies(service_main_test egomi_test_peer)
egomi_add_test(NAME systemd_health_test SOURCES systemd_health_test.cpp
  LIBS egomi_test_support LABEL integration TIMEOUT 60 LOCK dev_shm)
add_dependencies(systemd_health_test egomi_test_peer)

add_test(NAME install_tree COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(install_tree PROPERTIES LABELS integration TIMEOUT 120 RESOURCE_LOCK dev_shm)
add_test(NAME demo_runs COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/demo_test.sh ${PROJECT_SOURCE_DIR})
# The whole simulated robot: alone on the machine (RUN_SERIAL), as a user would run it.
set_tests_properties(demo_runs PROPERTIES LABELS integration TIMEOUT 300 RESOURCE_LOCK dev_shm RUN_SERIAL TRUE
  ENVIRONMENT "EGOMI_BUILD_DIR=${CMAKE_BINARY_DIR}")

# Components' own integration tests, one folder each.
file(GLOB component_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${component_dirs})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# Every shipped configuration passes its executable's strict check (--check-config).
foreach(pair "egomi_camera_svc:capture_svc" "egomi_vr_svc:capture_svc" "egomi_recorder_svc:capture_svc"
             "egomi_neck_driver:neck_driver" "egomi_arm_driver:arm_driver" "egomi_sparks_svc:sparks_svc")
  string(REPLACE ":" ";" parts ${pair})
  list(GET parts 0 exe)
  list(GET parts 1 file)
  if(TARGET ${exe})
    add_test(NAME shipped_config.${exe}
      COMMAND $<TARGET_FILE:${exe}> --config ${PROJECT_SOURCE_DIR}/deploy/config/${file}.yaml --check-config)
    set_tests_properties(shipped_config.${exe} PROPERTIES LABELS integration TIMEOUT 30)
  endif()
endforeach()
