# ik_svc unit tests: robot description, kinematics vs finite differences and KDL, solvers,
# target guard. kdl_reference is shared with tests/bench/ik_svc.
pkg_check_modules(IK_TEST_KDL REQUIRED IMPORTED_TARGET orocos-kdl)
add_library(egomi_ik_kdl_reference STATIC kdl_reference.cpp)
target_include_directories(egomi_ik_kdl_reference PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(egomi_ik_kdl_reference PUBLIC egomi_ik PkgConfig::IK_TEST_KDL)
egomi_warnings(egomi_ik_kdl_reference)

egomi_add_test(NAME ik_kinematics_test SOURCES kinematics_test.cpp
  LIBS egomi_ik_kdl_reference LABEL unit)
egomi_add_test(NAME ik_robot_scene_test SOURCES robot_scene_test.cpp LIBS egomi_ik LABEL unit)
egomi_add_test(NAME ik_solver_test SOURCES ik_solver_test.cpp LIBS egomi_ik LABEL unit TIMEOUT 300)
egomi_add_test(NAME ik_target_guard_test SOURCES target_guard_test.cpp LIBS egomi_ik LABEL unit)
egomi_add_test(NAME ik_joint_jump_guard_test SOURCES joint_jump_guard_test.cpp LIBS egomi_ik LABEL unit)
egomi_add_test(NAME ik_head_mount_test SOURCES head_mount_test.cpp LIBS egomi_ik LABEL unit)
egomi_add_test(NAME ik_nominal_posture_test SOURCES nominal_posture_test.cpp LIBS egomi_ik egomi_motors LABEL unit)
target_compile_definitions(ik_nominal_posture_test PRIVATE EGOMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
