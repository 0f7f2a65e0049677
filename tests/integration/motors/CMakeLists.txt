# The motor chain against the DM motor simulator over the userspace CAN bus (in-process, real
# UDP multicast on loopback), and the joint drivers as real processes over DDS.
egomi_add_test(NAME motor_chain_sim_test SOURCES motor_chain_sim_test.cpp
  LIBS egomi_motors egomi_dm_sim egomi_test_support LABEL integration TIMEOUT 180)
egomi_add_test(NAME motor_chain_homing_test SOURCES motor_chain_homing_test.cpp
  LIBS egomi_motors egomi_dm_sim egomi_test_support LABEL integration TIMEOUT 180)
egomi_add_test(NAME joint_driver_dds_test SOURCES joint_driver_dds_test.cpp
  LIBS egomi_motors egomi_dm_sim egomi_dds egomi_test_support LABEL integration TIMEOUT 240 LOCK dev_shm)
add_dependencies(joint_driver_dds_test egomi_neck_driver egomi_motor_reset)

# The same chain tests on real SocketCAN: vcan0 in the QEMU guest (tests/qemu), where the
# fixture switches to socketcan:vcan0 (kernel filters, error frames through the kernel).
if(COMMAND egomi_add_guest_test)
  egomi_add_guest_test(NAME motor_chain_qemu COMMAND motor_chain_sim_test TIMEOUT 300)
endif()
egomi_add_test(NAME arm_driver_dds_test SOURCES arm_driver_dds_test.cpp
  LIBS egomi_motors egomi_dm_sim egomi_dds egomi_test_support LABEL integration TIMEOUT 120 LOCK dev_shm)
add_dependencies(arm_driver_dds_test egomi_arm_driver)
