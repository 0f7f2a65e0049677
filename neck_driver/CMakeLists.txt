# neck_driver: the YAM neck's DM motors (services/motors does the work).
add_executable(egomi_neck_driver main.cpp)
target_link_libraries(egomi_neck_driver PRIVATE egomi_joint_driver)
egomi_warnings(egomi_neck_driver)
install(TARGETS egomi_neck_driver RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
