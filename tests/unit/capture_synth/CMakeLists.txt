# The scripted operator of ./egomi synth: determinism, smoothness, the tasks' steps.
egomi_add_test(NAME capture_synth_test SOURCES operator_script_test.cpp
  LIBS egomi_capture_synth LABEL unit)
