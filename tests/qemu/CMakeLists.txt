# SocketCAN tests in a QEMU guest running Debian's stock kernel (this host's kernel may have
# no CAN). The harness and egomi_add_guest_test(): EgomiGuestTest.cmake; docs/qemu.md.
include(${CMAKE_CURRENT_SOURCE_DIR}/EgomiGuestTest.cmake)

# Plain SocketCAN on vcan0, independent of the project's CAN code: proves the harness.
add_executable(vcan_smoke vcan_smoke.cpp)
set_target_properties(vcan_smoke PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
egomi_warnings(vcan_smoke)
egomi_add_guest_test(NAME vcan_smoke COMMAND vcan_smoke TIMEOUT 90)
