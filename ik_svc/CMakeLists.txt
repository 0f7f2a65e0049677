# ik_svc: robot description, kinematics, the body and head solvers, and the ik_svc service.
pkg_check_modules(IK_NLOPT REQUIRED IMPORTED_TARGET nlopt)
pkg_check_modules(IK_URDFDOM REQUIRED IMPORTED_TARGET urdfdom)

add_library(egomi_ik STATIC
  kinematic_chain.cpp
  robot_scene.cpp
  ik_solver.cpp
  body_solver.cpp
  head_solver.cpp
  target_guard.cpp
  measured_state.cpp
  joint_jump_guard.cpp
  neck_rate_limits.cpp)
target_include_directories(egomi_ik PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(egomi_ik PUBLIC egomi_math egomi_config egomi_core egomi_motors PkgConfig::IK_URDFDOM
  PRIVATE PkgConfig::IK_NLOPT)
egomi_warnings(egomi_ik)

add_executable(egomi_ik_svc main.cpp ik_service.cpp)
target_link_libraries(egomi_ik_svc PRIVATE egomi_ik egomi_dds)
egomi_warnings(egomi_ik_svc)

# The robot description travels with the executables (share/egomi/robot/).
file(GLOB ik_robot_files ${CMAKE_CURRENT_SOURCE_DIR}/robot/*)
file(COPY ${ik_robot_files} DESTINATION ${EGOMI_SHARE_DIR}/robot)
install(TARGETS egomi_ik_svc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${ik_robot_files} DESTINATION ${CMAKE_INSTALL_DATADIR}/egomi/robot)
