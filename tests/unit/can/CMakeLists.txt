# services/can without CAN hardware: frame helpers, error-frame goldens, the python-can wire
# format against python-can's own bytes, URL parsing, the userspace bus on loopback, and
# SocketCanBus over an injected socketpair. socketcan_bus_test also holds the vcan0 cases,
# skipped on this host (no CAN in the kernel) and run by the QEMU guest with
# EGOMI_REQUIRE_CAN=1. Suite names start with "can_" so that `ctest -R can` selects them.
egomi_add_test(NAME can_frame_test SOURCES can_frame_test.cpp
  LIBS egomi_can LABEL unit TIMEOUT 30)
egomi_add_test(NAME can_udp_wire_test SOURCES udp_wire_test.cpp
  LIBS egomi_can LABEL unit TIMEOUT 60)
egomi_add_test(NAME can_bus_url_test SOURCES bus_url_test.cpp
  LIBS egomi_can LABEL unit TIMEOUT 30)
egomi_add_test(NAME can_udp_bus_test SOURCES udp_bus_test.cpp
  LIBS egomi_can LABEL unit TIMEOUT 60)
egomi_add_test(NAME socketcan_bus_test SOURCES socketcan_bus_test.cpp
  LIBS egomi_can LABEL unit TIMEOUT 60)

# The same binary in the QEMU guest (tests/qemu, docs/qemu.md): vcan0 up, EGOMI_REQUIRE_CAN=1,
# so the can_socketcan_vcan cases run instead of skipping. Only where the harness exists.
if(COMMAND egomi_add_guest_test)
  egomi_add_guest_test(NAME socketcan_bus_qemu COMMAND socketcan_bus_test TIMEOUT 180)
endif()
