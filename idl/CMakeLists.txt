# Every DDS topic type of the stack (see docs/architecture.md for the topic graph).
egomi_idl_library(NAME egomi_msgs IDLS
  Common.idl Image.idl EndEffector.idl Joints.idl Gripper.idl Vr.idl Sparks.idl
  Health.idl EStop.idl Prompt.idl Reset.idl Recorder.idl)
install(FILES Common.idl Image.idl EndEffector.idl Joints.idl Gripper.idl Vr.idl Sparks.idl
  Health.idl EStop.idl Prompt.idl Reset.idl Recorder.idl DESTINATION ${CMAKE_INSTALL_DATADIR}/egomi/idl)
