# policy_gateway: openpi websocket client, observation assembly, temporal ensembling (the
# egomi_policy_gateway service), the replay policy server and policy-check.
find_package(Boost 1.74 REQUIRED)
find_package(OpenSSL REQUIRED)          # wss:// through Boost.Asio SSL
find_package(msgpack REQUIRED CONFIG)   # libmsgpack-cxx-dev: target msgpackc-cxx
# libopencv-imgproc-dev ships no CMake package (only libopencv-dev does, with every module):
# find the two libraries directly.
find_path(EGOMI_OPENCV_INCLUDE_DIR opencv2/imgproc.hpp PATH_SUFFIXES opencv4 REQUIRED)
find_library(EGOMI_OPENCV_CORE opencv_core REQUIRED)
find_library(EGOMI_OPENCV_IMGPROC opencv_imgproc REQUIRED)
if(NOT TARGET egomi_opencv)
  add_library(egomi_opencv INTERFACE)
  target_include_directories(egomi_opencv SYSTEM INTERFACE ${EGOMI_OPENCV_INCLUDE_DIR})
  target_link_libraries(egomi_opencv INTERFACE ${EGOMI_OPENCV_IMGPROC} ${EGOMI_OPENCV_CORE})
endif()

# Pure protocol layer and ensembling: no I/O, unit tested and fuzzed.
add_library(egomi_gateway_protocol STATIC ndarray.cpp openpi_protocol.cpp temporal_ensembler.cpp
  episode.cpp)
target_include_directories(egomi_gateway_protocol PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(egomi_gateway_protocol PUBLIC MSGPACK_NO_BOOST)
target_link_libraries(egomi_gateway_protocol PUBLIC msgpackc-cxx egomi_math)
set_target_properties(egomi_gateway_protocol PROPERTIES POSITION_INDEPENDENT_CODE ON)
egomi_warnings(egomi_gateway_protocol)

# Network and image pieces.
add_library(egomi_gateway STATIC backoff.cpp openpi_client.cpp image_preprocessor.cpp gateway_config.cpp replay_server.cpp
  robot_readiness.cpp)
target_include_directories(egomi_gateway PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(egomi_gateway PUBLIC egomi_gateway_protocol Boost::boost OpenSSL::SSL OpenSSL::Crypto
  egomi_opencv egomi_config egomi_core Threads::Threads)
egomi_warnings(egomi_gateway)
# Boost.Asio 1.74's scheduler trips GCC 12's middle-end -Wnull-dereference once inlined
# (a false positive inside /usr/include/boost/asio/detail/impl/scheduler.ipp that system-
# header suppression does not cover): off for the two files that instantiate Asio.
set_source_files_properties(openpi_client.cpp replay_server.cpp PROPERTIES
  COMPILE_OPTIONS -Wno-null-dereference)

add_executable(egomi_policy_gateway policy_gateway_main.cpp policy_gateway_service.cpp)
target_link_libraries(egomi_policy_gateway PRIVATE egomi_gateway egomi_dds)
egomi_warnings(egomi_policy_gateway)

add_executable(egomi_replay_server replay_server_main.cpp)
target_link_libraries(egomi_replay_server PRIVATE egomi_gateway egomi_core CLI11::CLI11)
egomi_warnings(egomi_replay_server)

add_executable(egomi_policy_check policy_check_main.cpp)
target_link_libraries(egomi_policy_check PRIVATE egomi_gateway egomi_core CLI11::CLI11
  nlohmann_json::nlohmann_json)
egomi_warnings(egomi_policy_check)

install(TARGETS egomi_policy_gateway egomi_replay_server egomi_policy_check
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES egomi-commands.bash DESTINATION ${CMAKE_INSTALL_DATADIR}/egomi/egomi-commands.d
  RENAME policy_gateway.bash)
