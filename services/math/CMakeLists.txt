# egomi_math: SE(3) helpers, rot6d, the 29-D end-effector vector and its twist, relative
# model input and action chunks, VR-to-base alignment, the weighted SE(3) mean and human
# head poses about a neck pivot. Pure math, no I/O.
add_library(egomi_math STATIC
  se3.cpp
  rot6d.cpp
  ee_vector.cpp
  ee_twist.cpp
  relative.cpp
  vr_alignment.cpp
  weighted_mean.cpp
  head_pivot.cpp)
target_include_directories(egomi_math PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(egomi_math PUBLIC Eigen3::Eigen)
target_compile_features(egomi_math PUBLIC cxx_std_20)
set_target_properties(egomi_math PROPERTIES POSITION_INDEPENDENT_CODE ON)
egomi_warnings(egomi_math)
