# gripper_driver's pure layers: Modbus RTU frames and CRC against the manual's golden bytes,
# register packing and names, calibration, and the simulated gripper's behaviour.
egomi_add_test(NAME gripper_protocol_test SOURCES protocol_test.cpp calibration_test.cpp
  LIBS egomi_gripper_protocol LABEL unit)
egomi_add_test(NAME gripper_model_test SOURCES gripper_model_test.cpp
  LIBS egomi_gripper LABEL unit)
