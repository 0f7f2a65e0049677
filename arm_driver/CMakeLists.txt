# arm_driver: the torso and arm DM motors, one bus per group (services/motors does the work).
add_executable(egomi_arm_driver main.cpp)
target_link_libraries(egomi_arm_driver PRIVATE egomi_joint_driver)
egomi_warnings(egomi_arm_driver)
install(TARGETS egomi_arm_driver RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
