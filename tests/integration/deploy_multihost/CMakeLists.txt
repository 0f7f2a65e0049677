# Several machines (docs/multi_host.md).
#   deploy_multihost_dds_profiles: `./egomi dds-profiles` (arguments, output, Fast DDS accepts
#     it); no root needed, one host, so it takes the dev_shm lock like other DDS tests.
# The other two build three network namespaces robot / gpu / rig on a bridge, multicast
# dropped between them, a private /dev/shm each; they need root and exit 77 (ctest: skipped)
# with the reason otherwise.
#   deploy_multihost_discovery: the DDS profiles of deploy/dds: egomi.lan (multicast) cut off
#     when multicast is blocked, two discovery servers with one killed, static peers.
#   deploy_multihost_stack: the simulated robot split over the three hosts with egomi_launch,
#     discovery through the servers, checked end to end. RUN_SERIAL: it runs ~20 processes.
add_test(NAME deploy_multihost_dds_profiles
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dds_profiles_test.sh ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(deploy_multihost_dds_profiles PROPERTIES LABELS integration TIMEOUT 60
  RESOURCE_LOCK dev_shm)
add_test(NAME deploy_multihost_discovery
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/discovery_test.sh ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(deploy_multihost_discovery PROPERTIES LABELS integration TIMEOUT 240
  SKIP_RETURN_CODE 77)
add_test(NAME deploy_multihost_stack
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/stack_test.sh ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(deploy_multihost_stack PROPERTIES LABELS integration TIMEOUT 420 RUN_SERIAL TRUE
  SKIP_RETURN_CODE 77)
