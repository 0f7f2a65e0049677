# capture_svc/convert: validation reasons, resampling and the base-frame transforms on
# episodes recorded through the real recorder, CSV parsing, the pose track.
add_library(egomi_convert_test_support STATIC raw_episode_builder.cpp)
target_include_directories(egomi_convert_test_support PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(egomi_convert_test_support PUBLIC egomi_recorder egomi_math nlohmann_json::nlohmann_json)
egomi_warnings(egomi_convert_test_support)

egomi_add_test(NAME capture_convert_plan_test SOURCES episode_plan_test.cpp
  LIBS egomi_convert_lib egomi_convert_test_support LABEL unit TIMEOUT 180)
egomi_add_test(NAME capture_convert_settings_test SOURCES convert_settings_test.cpp
  LIBS egomi_convert_lib egomi_convert_test_support LABEL unit)
target_compile_definitions(capture_convert_settings_test PRIVATE EGOMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
