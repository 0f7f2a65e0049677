# The shared service framework: math, configuration, logging, DDS node, health.
add_subdirectory(math)
add_subdirectory(config)
add_subdirectory(core)
add_subdirectory(dds)
add_subdirectory(tools)
