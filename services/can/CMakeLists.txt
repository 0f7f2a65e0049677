# egomi_can: the CAN transports behind CanBus (SocketCAN, python-can's udp_multicast
# userspace bus), open_bus() from a URL, frame and error-frame helpers; egomi_can_dump.
find_package(msgpack REQUIRED CONFIG)   # libmsgpack-cxx-dev (header-only): msgpackc-cxx

add_library(egomi_can STATIC
  can_frame.cpp can_error.cpp can_filter.cpp udp_wire.cpp udp_bus.cpp socketcan_bus.cpp
  bus_url.cpp poll_wait.cpp can_bus.cpp)
target_include_directories(egomi_can PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(egomi_can PRIVATE MSGPACK_NO_BOOST)
target_link_libraries(egomi_can PUBLIC egomi_core PRIVATE msgpackc-cxx)
set_target_properties(egomi_can PROPERTIES POSITION_INDEPENDENT_CODE ON)
egomi_warnings(egomi_can)

add_executable(egomi_can_dump can_dump_main.cpp)
target_link_libraries(egomi_can_dump PRIVATE egomi_can CLI11::CLI11)
egomi_warnings(egomi_can_dump)

install(TARGETS egomi_can_dump RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
