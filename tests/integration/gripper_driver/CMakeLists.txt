# gripper_driver over a real pseudo-terminal: the libmodbus driver against the simulator
# (wire bytes, activation, objects, faults, unplug, bus errors), and the driver service over
# DDS (command topic to simulated fingers and back, gripper-reset, drive-by-wire tracking).
egomi_add_test(NAME gripper_pty_test SOURCES gripper_pty_test.cpp gripper_fault_test.cpp
  gripper_lifecycle_test.cpp
  LIBS egomi_gripper LABEL integration TIMEOUT 120)
egomi_add_test(NAME gripper_dds_test SOURCES gripper_dds_test.cpp
  LIBS egomi_gripper egomi_test_support LABEL integration TIMEOUT 180 LOCK dev_shm)
add_dependencies(gripper_dds_test egomi_gripper_driver egomi_gripper_reset egomi_gripper_trigger
  egomi_gripper_sim)
