# Unit tests of the generated message types.
egomi_add_test(NAME idl_plain_layout_test SOURCES plain_layout_test.cpp
  LIBS egomi_test_support LABEL unit)
