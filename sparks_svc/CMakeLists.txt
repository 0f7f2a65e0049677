# sparks_svc: SPARKS keyframe memory (docs/sparks.md). The selection library (pure, no I/O:
# capture_svc/convert links it to index during conversion), the online service, the offline
# dataset indexer and the memory-task evaluation.
add_library(egomi_sparks STATIC sparks_params.cpp head_view.cpp keyframe_selector.cpp index_episode.cpp)
target_include_directories(egomi_sparks PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(egomi_sparks PUBLIC egomi_math nlohmann_json::nlohmann_json)
set_target_properties(egomi_sparks PROPERTIES POSITION_INDEPENDENT_CODE ON)
egomi_warnings(egomi_sparks)

# The online memory without DDS (frame slots, pose pairing) and the configuration.
add_library(egomi_sparks_online STATIC frame_store.cpp pose_history.cpp online_memory.cpp sparks_config.cpp)
target_include_directories(egomi_sparks_online PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(egomi_sparks_online PUBLIC egomi_sparks egomi_config)
egomi_warnings(egomi_sparks_online)

add_executable(egomi_sparks_svc sparks_main.cpp sparks_service.cpp)
target_link_libraries(egomi_sparks_svc PRIVATE egomi_sparks_online egomi_dds egomi_core)
egomi_warnings(egomi_sparks_svc)

# ./egomi sparks index: the keyframe column of a converted dataset.
add_library(egomi_sparks_dataset STATIC dataset_indexer.cpp)
target_include_directories(egomi_sparks_dataset PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(egomi_sparks_dataset PUBLIC egomi_sparks egomi_parquet egomi_convert_lib nlohmann_json::nlohmann_json)
egomi_warnings(egomi_sparks_dataset)

add_executable(egomi_sparks_index sparks_index_main.cpp)
target_link_libraries(egomi_sparks_index PRIVATE egomi_sparks_dataset egomi_sparks_online egomi_core CLI11::CLI11)
egomi_warnings(egomi_sparks_index)

# ./egomi sparks eval: keyframe recall on the scripted memory task (capture_svc/synth's
# operator, capture_svc/camera's scene and camera model).
add_library(egomi_sparks_eval STATIC memory_eval.cpp eval_report.cpp)
target_include_directories(egomi_sparks_eval PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(egomi_sparks_eval PUBLIC egomi_sparks egomi_capture_synth egomi_capture_camera
  nlohmann_json::nlohmann_json)
egomi_warnings(egomi_sparks_eval)

add_executable(egomi_sparks_eval_cli sparks_eval_main.cpp)
set_target_properties(egomi_sparks_eval_cli PROPERTIES OUTPUT_NAME egomi_sparks_eval)
target_link_libraries(egomi_sparks_eval_cli PRIVATE egomi_sparks_eval egomi_sparks_online egomi_core CLI11::CLI11)
egomi_warnings(egomi_sparks_eval_cli)

install(TARGETS egomi_sparks_svc egomi_sparks_index egomi_sparks_eval_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# egomi-commands.bash is installed by deploy/CMakeLists.txt with every component's.
