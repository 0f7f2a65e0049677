# services/dm: the Damiao (DM) motor protocol (pure codec), the simulated motors (pure model
# with bus timing) and the simulator runner and executable over a CanBus (egomi_can).

# The pure codec: no I/O, golden-byte tested (tests/unit/dm/dm_protocol_test.cpp).
add_library(egomi_dm_protocol STATIC dm_protocol.cpp)
target_include_directories(egomi_dm_protocol PUBLIC ${PROJECT_SOURCE_DIR})
egomi_warnings(egomi_dm_protocol)

# The pure simulator model: motors, registers, dynamics, faults, bus timeline. Uses only the
# CanFrame struct (a header), so it builds and is tested without any transport.
add_library(egomi_dm_sim_model STATIC bus_timing.cpp simulated_motor.cpp motor_bank.cpp
  motor_spec.cpp)
target_include_directories(egomi_dm_sim_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(egomi_dm_sim_model PUBLIC egomi_dm_protocol)
egomi_warnings(egomi_dm_sim_model)

# The runner over a real bus (either transport through open_bus), and the executable.
if(TARGET egomi_can)
  add_library(egomi_dm_sim STATIC sim_bus_runner.cpp)
  target_include_directories(egomi_dm_sim PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(egomi_dm_sim PUBLIC egomi_dm_sim_model egomi_can egomi_core)
  egomi_warnings(egomi_dm_sim)

  add_executable(egomi_motor_sim motor_sim_main.cpp)
  target_link_libraries(egomi_motor_sim PRIVATE egomi_dm_sim egomi_dds)
  egomi_warnings(egomi_motor_sim)
  install(TARGETS egomi_motor_sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
