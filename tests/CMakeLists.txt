# Unit tests, DDS loopback integration tests and benchmarks.
add_subdirectory(unit/math)
add_subdirectory(unit/config)
add_subdirectory(unit/core)
add_subdirectory(unit/idl)
add_subdirectory(support)
add_subdirectory(integration)
add_subdirectory(bench)
