# The motor chain's pure parts: interpolation within limits, homing, chain configuration.
egomi_add_test(NAME motors_unit_test SOURCES joint_interpolator_test.cpp homing_test.cpp
  chain_config_test.cpp LIBS egomi_motors LABEL unit)
target_compile_definitions(motors_unit_test PRIVATE EGOMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
