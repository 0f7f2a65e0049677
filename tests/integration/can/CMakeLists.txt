# services/can against real python-can (Debian python3-can 4.1) on its udp_multicast
# interface, inside a network namespace the test creates (needs root for `ip netns`; skips
# loudly otherwise).
egomi_add_test(NAME can_python_interop_test SOURCES python_interop_test.cpp
  LIBS egomi_can LABEL integration TIMEOUT 120)
target_compile_definitions(can_python_interop_test PRIVATE
  EGOMI_CAN_PYTHON_PEER="${CMAKE_CURRENT_SOURCE_DIR}/python_can_peer.py")
