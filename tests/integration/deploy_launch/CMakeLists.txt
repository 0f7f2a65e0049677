# egomi_launch / egomi_status (deploy/launcher, docs/deploy.md "Running in the foreground"):
#   deploy_launch_unit_file_test: the pure unit-file, role and ordering layer (golden inputs,
#     bad lines, the shipped deploy/ tree) and the status table;
#   deploy_launch_processes: real processes on a test role (order, JOB, restart, watchdog, exit 2,
#     SIGINT, start-up failure);
#   deploy_launch_sim: `egomi_launch --sim` with the shipped sim.yaml, `egomi_status --once`
#     lists every service ACTIVE, clean stop (heavy: 16 services on one host, run alone).
egomi_add_test(NAME deploy_launch_unit_file_test SOURCES unit_file_test.cpp status_table_test.cpp
  LIBS egomi_launch_plan egomi_status_table LABEL unit)
target_compile_definitions(deploy_launch_unit_file_test PRIVATE EGOMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_test(NAME deploy_launch_processes COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/launch_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(deploy_launch_processes PROPERTIES LABELS integration TIMEOUT 180 RESOURCE_LOCK dev_shm)

add_test(NAME deploy_launch_sim COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sim_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(deploy_launch_sim PROPERTIES LABELS integration TIMEOUT 300 RESOURCE_LOCK dev_shm RUN_SERIAL TRUE)
