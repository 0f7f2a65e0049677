# Command-line tools on the service framework: the demo state source and topic inspection.
add_executable(egomi_demo_source demo_source.cpp)
target_link_libraries(egomi_demo_source PRIVATE egomi_dds egomi_math)
egomi_warnings(egomi_demo_source)

add_executable(egomi_topic topic_echo.cpp)
target_link_libraries(egomi_topic PRIVATE egomi_dds egomi_math)
egomi_warnings(egomi_topic)

install(TARGETS egomi_demo_source egomi_topic RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
