# services/dm without a bus: the Damiao codec's golden bytes, and the simulated motors (model,
# registers, faults, timeout, bus timing).
egomi_add_test(NAME dm_protocol_test SOURCES dm_protocol_test.cpp
  LIBS egomi_dm_protocol LABEL unit TIMEOUT 30)
egomi_add_test(NAME dm_sim_model_test SOURCES simulated_motor_test.cpp motor_bank_test.cpp
  bus_timing_test.cpp motor_spec_test.cpp
  LIBS egomi_dm_sim_model LABEL unit TIMEOUT 60)
