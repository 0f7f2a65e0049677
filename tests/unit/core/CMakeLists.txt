# Unit tests of services/core.
egomi_add_test(NAME core_test SOURCES loop_monitor_test.cpp shutdown_signal_test.cpp
  LIBS egomi_core LABEL unit)
