# Unit tests of egomi_config: typed reads, unknown keys, files and sections, suggestions.
egomi_add_test(NAME config_test
  SOURCES
    config_file_test.cpp
    section_structure_test.cpp
    section_values_test.cpp
    suggest_test.cpp
    unknown_keys_test.cpp
  LIBS egomi_config
  LABEL unit)
