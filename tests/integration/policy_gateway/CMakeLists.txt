# policy_gateway integration tests: the client against the replay server over loopback
# (real processes, kill and restart), an openpi-style Python client, and the gateway
# service end to end over DDS.
egomi_add_test(NAME gateway_client_test SOURCES client_replay_test.cpp
  LIBS egomi_gateway egomi_test_support LABEL integration TIMEOUT 120)
add_dependencies(gateway_client_test egomi_replay_server egomi_policy_check)
target_compile_definitions(gateway_client_test PRIVATE
  EGOMI_PY_CLIENT="${CMAKE_CURRENT_SOURCE_DIR}/openpi_style_client.py"
  EGOMI_PY_PING_SERVER="${CMAKE_CURRENT_SOURCE_DIR}/ping_server.py")
egomi_add_test(NAME gateway_loopback_test SOURCES gateway_loopback_test.cpp
  LIBS egomi_gateway egomi_test_support LABEL integration TIMEOUT 180 LOCK dev_shm)
add_dependencies(gateway_loopback_test egomi_replay_server egomi_policy_gateway)
