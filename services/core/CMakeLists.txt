# egomi_core: logging, clocks, shutdown signals, systemd notify, loop and error statistics,
# the shipped data folder.
add_library(egomi_core STATIC
  log.cpp shutdown_signal.cpp systemd_notify.cpp loop_monitor.cpp error_counters.cpp
  stdin_commands.cpp share_dir.cpp)
target_include_directories(egomi_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(egomi_core PUBLIC spdlog::spdlog Threads::Threads PRIVATE PkgConfig::SYSTEMD)
egomi_warnings(egomi_core)
