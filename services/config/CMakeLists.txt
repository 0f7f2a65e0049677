# egomi_config: validated YAML configuration (sections, typed reads, unknown-key check).
add_library(egomi_config STATIC
  config_error.cpp
  config_file.cpp
  range.cpp
  section.cpp
  section_values.cpp
  detail/document.cpp
  detail/map_state.cpp
  detail/scalar.cpp
  detail/suggest.cpp)
target_include_directories(egomi_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(egomi_config PUBLIC yaml-cpp)
target_compile_features(egomi_config PUBLIC cxx_std_20)
egomi_warnings(egomi_config)
