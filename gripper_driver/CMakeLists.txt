# gripper_driver: Robotiq 2F-85 over Modbus RTU (libmodbus), its simulator on a pty, the
# driver service, the reset and drive-by-wire tools.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBMODBUS REQUIRED IMPORTED_TARGET libmodbus)

# The pure protocol layer: no I/O, golden-byte tested.
add_library(egomi_gripper_protocol STATIC modbus_rtu.cpp robotiq_registers.cpp calibration.cpp)
target_include_directories(egomi_gripper_protocol PUBLIC ${PROJECT_SOURCE_DIR})
egomi_warnings(egomi_gripper_protocol)

# The driver over libmodbus, and the simulator (model + RTU slave on a pty).
add_library(egomi_gripper STATIC rtu_master.cpp gripper_driver.cpp gripper_model.cpp pty_pair.cpp
  gripper_simulator.cpp)
target_include_directories(egomi_gripper PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(egomi_gripper PUBLIC egomi_gripper_protocol egomi_core egomi_msgs
  PkgConfig::LIBMODBUS)
egomi_warnings(egomi_gripper)

add_executable(egomi_gripper_driver driver_main.cpp)
target_link_libraries(egomi_gripper_driver PRIVATE egomi_gripper egomi_dds)
egomi_warnings(egomi_gripper_driver)

add_executable(egomi_gripper_sim sim_main.cpp)
target_link_libraries(egomi_gripper_sim PRIVATE egomi_gripper egomi_dds)
egomi_warnings(egomi_gripper_sim)

add_executable(egomi_gripper_reset reset_main.cpp)
target_link_libraries(egomi_gripper_reset PRIVATE egomi_dds)
egomi_warnings(egomi_gripper_reset)

add_executable(egomi_gripper_trigger trigger_main.cpp)
target_link_libraries(egomi_gripper_trigger PRIVATE egomi_dds)
egomi_warnings(egomi_gripper_trigger)

install(TARGETS egomi_gripper_driver egomi_gripper_sim egomi_gripper_reset egomi_gripper_trigger
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
