# The real egomi_motor_sim process on the userspace bus (a group and port of its own per
# test): MIT commands from a UdpBus answered by id with the right values, registers, stdin
# fault and garbage injection, bus timing seen from outside. The simulator opens a DDS
# participant (service_main), hence the dev_shm lock.
egomi_add_test(NAME motor_sim_process_test SOURCES motor_sim_process_test.cpp
  LIBS egomi_dm_protocol egomi_can egomi_test_support LABEL integration TIMEOUT 120 LOCK dev_shm)
add_dependencies(motor_sim_process_test egomi_motor_sim)
# SimBusRunner in-process (the fault-injection API), on real UDP sockets, no DDS.
egomi_add_test(NAME sim_bus_runner_test SOURCES sim_bus_runner_test.cpp
  LIBS egomi_dm_sim egomi_test_support LABEL integration TIMEOUT 60)
