# ./egomi convert and ./egomi dataset as processes on ./egomi synth episodes: fault
# rejection, DuckDB and libavformat read-back, kill -9 and resume, shards and merge,
# the openpi module on dataset rows.
if(TARGET egomi_convert AND TARGET egomi_synth)
  egomi_add_test(NAME capture_convert_process_test SOURCES convert_process_test.cpp
    LIBS egomi_convert_lib egomi_convert_test_support egomi_test_support LABEL integration TIMEOUT 600)
  target_compile_definitions(capture_convert_process_test PRIVATE EGOMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(capture_convert_process_test egomi_convert egomi_dataset egomi_synth)
endif()
