# ./egomi synth: complete, checked, deterministic episodes with optional faults.
if(TARGET egomi_synth)
  egomi_add_test(NAME capture_synth_process_test SOURCES synth_test.cpp
    LIBS egomi_test_support Eigen3::Eigen LABEL integration TIMEOUT 300)
  add_dependencies(capture_synth_process_test egomi_synth egomi_record)
endif()
