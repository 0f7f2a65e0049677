# End-to-end faults of the whole simulated robot under egomi_launch --sim (docs/deploy.md,
# "Faults"): real processes, real DDS, the CAN frames the drivers send to the simulators.
egomi_add_test(NAME deploy_faults_test SOURCES fault_test.cpp sim_stack.cpp bus_watch.cpp
  LIBS egomi_can egomi_dm_protocol egomi_motors egomi_config egomi_dds egomi_test_support nlohmann_json::nlohmann_json
  LABEL integration TIMEOUT 600 LOCK dev_shm SERIAL)
target_compile_definitions(deploy_faults_test PRIVATE EGOMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
