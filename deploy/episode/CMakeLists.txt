# The episode monitor of `./egomi demo`: a pure evaluation library (unit tested) and the DDS
# executable that records one episode and writes the report (docs/demo.md).
add_library(egomi_episode STATIC seq_tracker.cpp tracking.cpp episode_summary.cpp summary_text.cpp svg_plot.cpp
  html_report.cpp timer_probe.cpp)
target_include_directories(egomi_episode PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(egomi_episode PUBLIC egomi_math egomi_core nlohmann_json::nlohmann_json spdlog::spdlog)
egomi_warnings(egomi_episode)

add_executable(egomi_episode_monitor monitor_main.cpp)
target_link_libraries(egomi_episode_monitor PRIVATE egomi_episode egomi_dds egomi_gateway_protocol)
egomi_warnings(egomi_episode_monitor)
install(TARGETS egomi_episode_monitor RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
