# The motor chain runtime the joint drivers share (per-bus loop, interpolation, homing, safety), and
# the service that wires chains to DDS (JointDriverService, used by neck_driver and arm_driver).
add_library(egomi_motors STATIC chain_config.cpp chain_homing.cpp homing_profile.cpp
  joint_interpolator.cpp motor_chain.cpp)
target_include_directories(egomi_motors PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(egomi_motors PUBLIC egomi_can egomi_dm_protocol egomi_config egomi_core)
egomi_warnings(egomi_motors)

add_library(egomi_joint_driver STATIC joint_driver_service.cpp)
target_include_directories(egomi_joint_driver PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(egomi_joint_driver PUBLIC egomi_motors egomi_dds egomi_msgs)
egomi_warnings(egomi_joint_driver)

add_executable(egomi_motor_reset reset_main.cpp)
target_link_libraries(egomi_motor_reset PRIVATE egomi_dds egomi_msgs)
egomi_warnings(egomi_motor_reset)
install(TARGETS egomi_motor_reset RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
