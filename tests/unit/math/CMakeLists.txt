# Unit tests of egomi_math: randomized round trips (fixed seeds), degenerate inputs and
# error messages, one binary per library file.
egomi_add_test(NAME math_se3_test SOURCES se3_test.cpp LIBS egomi_math LABEL unit)
egomi_add_test(NAME math_rot6d_test SOURCES rot6d_test.cpp LIBS egomi_math LABEL unit)
egomi_add_test(NAME math_ee_vector_test SOURCES ee_vector_test.cpp LIBS egomi_math
  LABEL unit)
egomi_add_test(NAME math_relative_test SOURCES relative_test.cpp LIBS egomi_math
  LABEL unit)
egomi_add_test(NAME math_vr_alignment_test SOURCES vr_alignment_test.cpp LIBS egomi_math
  LABEL unit)
egomi_add_test(NAME math_weighted_mean_test SOURCES weighted_mean_test.cpp LIBS egomi_math
  LABEL unit)
egomi_add_test(NAME math_head_pivot_test SOURCES head_pivot_test.cpp LIBS egomi_math
  LABEL unit)
egomi_add_test(NAME math_ee_twist_test SOURCES ee_twist_test.cpp LIBS egomi_math LABEL unit)
