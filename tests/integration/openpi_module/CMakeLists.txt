# The numpy package policy_gateway/python/egomi_openpi (openpi training side) against the
# C++ egomi_math (robot side), and the package's own Python unit tests.
set(EGOMI_PY_SOURCE_DIR ${PROJECT_SOURCE_DIR}/policy_gateway/python)

egomi_add_test(NAME openpi_module_test SOURCES openpi_module_test.cpp
  LIBS egomi_math nlohmann_json::nlohmann_json LABEL integration TIMEOUT 120)
target_compile_definitions(openpi_module_test PRIVATE
  EGOMI_PY_PATH="${EGOMI_PY_SOURCE_DIR}"
  EGOMI_PY_COMPARE="${CMAKE_CURRENT_SOURCE_DIR}/compare_with_cpp.py")

# Exit code 77 (no numpy in /usr/bin/python3) reports the test as skipped.
add_test(NAME openpi_module_python_unit
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_egomi_openpi.py)
set_tests_properties(openpi_module_python_unit PROPERTIES LABELS unit TIMEOUT 60
  SKIP_RETURN_CODE 77
  ENVIRONMENT "PYTHONPATH=${EGOMI_PY_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
