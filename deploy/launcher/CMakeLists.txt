# egomi_launch (`./egomi up`) and egomi_status (`./egomi status`): the stack in the foreground,
# and a live table of the health topic (docs/deploy.md, "Running in the foreground").
find_package(nlohmann_json REQUIRED)

# The unit-file and role layer, pure (tests/integration/deploy_launch tests it with golden files).
add_library(egomi_launch_plan STATIC unit_file.cpp launch_plan.cpp)
target_include_directories(egomi_launch_plan PUBLIC ${PROJECT_SOURCE_DIR})
egomi_warnings(egomi_launch_plan)

add_executable(egomi_launch launch_main.cpp supervisor.cpp notify_socket.cpp child_process.cpp unit_output.cpp)
target_link_libraries(egomi_launch PRIVATE egomi_launch_plan CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(egomi_launch PRIVATE EGOMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
egomi_warnings(egomi_launch)

# The status table, pure formatting (tested in tests/integration/deploy_launch).
add_library(egomi_status_table STATIC status_table.cpp)
target_include_directories(egomi_status_table PUBLIC ${PROJECT_SOURCE_DIR})
egomi_warnings(egomi_status_table)

add_executable(egomi_status status_main.cpp)
target_link_libraries(egomi_status PRIVATE egomi_status_table egomi_dds)
egomi_warnings(egomi_status)

install(TARGETS egomi_launch egomi_status RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
