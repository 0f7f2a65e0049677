# Test support: child processes, the DDS loopback harness, sample messages, the test peer.
add_library(egomi_test_support STATIC process.cpp dds_harness.cpp sample_messages.cpp)
target_include_directories(egomi_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(egomi_test_support PUBLIC egomi_dds)
egomi_warnings(egomi_test_support)

add_executable(egomi_test_peer test_peer.cpp)
target_link_libraries(egomi_test_peer PRIVATE egomi_test_support)
egomi_warnings(egomi_test_peer)
