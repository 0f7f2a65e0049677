# egomi_dds: participant from XML profiles, typed writers/readers with named QoS, health
# reporting, and the common service main().
add_library(egomi_dds STATIC participant.cpp health_reporter.cpp node.cpp service_main.cpp lifecycle_name.cpp
  fastdds_log.cpp)
target_include_directories(egomi_dds PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(egomi_dds PUBLIC egomi_msgs egomi_core egomi_config fastrtps CLI11::CLI11)
egomi_warnings(egomi_dds)
