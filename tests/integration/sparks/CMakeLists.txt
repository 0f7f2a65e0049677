# sparks_svc integration tests: the service as a real process over loopback DDS (its memory
# equals the offline index of the same stream), and ./egomi sparks index on a dataset in
# ./egomi convert's layout, and the whole pipeline.
egomi_add_test(NAME sparks_service_test SOURCES sparks_service_test.cpp
  LIBS egomi_sparks egomi_test_support LABEL integration TIMEOUT 120 LOCK dev_shm)
add_dependencies(sparks_service_test egomi_sparks_svc)
egomi_add_test(NAME sparks_index_test SOURCES sparks_index_test.cpp
  LIBS egomi_sparks_dataset egomi_parquet egomi_test_support LABEL integration TIMEOUT 120)
add_dependencies(sparks_index_test egomi_sparks_index)
# The whole pipeline (synth -> convert -> sparks index -> dataset check), when those parts exist.
if(TARGET egomi_convert AND TARGET egomi_synth AND TARGET egomi_dataset)
  egomi_add_test(NAME sparks_pipeline_test SOURCES sparks_pipeline_test.cpp
    LIBS egomi_sparks_dataset egomi_parquet egomi_test_support LABEL integration TIMEOUT 600)
  add_dependencies(sparks_pipeline_test egomi_sparks_index egomi_synth egomi_convert egomi_dataset)
endif()
