# policy_gateway unit tests: protocol golden bytes, strict response validation, ensembling
# against an offline ACT reference, resize-with-pad, episodes, configuration.
egomi_add_test(NAME gateway_protocol_test SOURCES protocol_test.cpp
  LIBS egomi_gateway_protocol LABEL unit)
egomi_add_test(NAME gateway_ensembler_test SOURCES ensembler_test.cpp
  LIBS egomi_gateway_protocol LABEL unit)
egomi_add_test(NAME gateway_image_config_test SOURCES image_config_test.cpp
  LIBS egomi_gateway LABEL unit)
egomi_add_test(NAME gateway_synthetic_episode_test SOURCES synthetic_episode_test.cpp
  LIBS egomi_gateway_protocol LABEL unit)
egomi_add_test(NAME gateway_robot_readiness_test SOURCES robot_readiness_test.cpp
  LIBS egomi_gateway LABEL unit)

# Fuzz target of the response decoder: libFuzzer needs clang (the project builds with g++),
# so it is compiled by a custom command and run for 60 s by ctest (label fuzz).
find_program(EGOMI_CLANGXX clang++)
if(EGOMI_CLANGXX)
  set(fuzz_bin ${CMAKE_BINARY_DIR}/tests/gateway_response_fuzzer)
  set(fuzz_src ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_response_decoder.cpp
               ${PROJECT_SOURCE_DIR}/policy_gateway/ndarray.cpp
               ${PROJECT_SOURCE_DIR}/policy_gateway/openpi_protocol.cpp)
  add_custom_command(OUTPUT ${fuzz_bin}
    COMMAND ${EGOMI_CLANGXX} -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined
            -fno-sanitize-recover=undefined -DMSGPACK_NO_BOOST -DMSGPACK_DEFAULT_API_VERSION=3
            -Wall -Wextra -Wpedantic -Wshadow -Wold-style-cast
            -I${PROJECT_SOURCE_DIR} -isystem /usr/include/eigen3 ${fuzz_src} -o ${fuzz_bin}
    DEPENDS ${fuzz_src} ${PROJECT_SOURCE_DIR}/policy_gateway/ndarray.hpp
            ${PROJECT_SOURCE_DIR}/policy_gateway/openpi_protocol.hpp
    COMMENT "clang++ libFuzzer gateway_response_fuzzer" VERBATIM)
  add_custom_target(gateway_response_fuzzer ALL DEPENDS ${fuzz_bin})
  add_test(NAME gateway_response_fuzz
    COMMAND ${fuzz_bin} -max_total_time=60 -max_len=65536 -rss_limit_mb=1024 -seed=1
            -print_final_stats=1)
  set_tests_properties(gateway_response_fuzz PROPERTIES LABELS fuzz TIMEOUT 180)
else()
  message(WARNING "clang++ not found: the gateway response fuzz target is not built")
endif()
