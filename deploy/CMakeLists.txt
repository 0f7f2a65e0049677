# Deployment files: Fast DDS profiles, systemd units and host roles (copied into the build tree's share/ so executables
# find them next to themselves, exactly as after install) and configuration examples.
set(EGOMI_DDS_PROFILES_SRC ${CMAKE_CURRENT_SOURCE_DIR}/dds/egomi_profiles.xml)
configure_file(${EGOMI_DDS_PROFILES_SRC} ${EGOMI_SHARE_DIR}/dds/egomi_profiles.xml COPYONLY)
install(FILES ${EGOMI_DDS_PROFILES_SRC} DESTINATION ${CMAKE_INSTALL_DATADIR}/egomi/dds)
install(DIRECTORY config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/egomi/config)
# The neck driver's file in the build tree's share/ too: ik_svc reads the neck's rate limits
# from it when its own configuration names no driver file (docs/ik_svc.md).
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/config/neck_driver.yaml ${EGOMI_SHARE_DIR}/config/neck_driver.yaml COPYONLY)

# Components' ./egomi commands, for the installed front-end.
file(GLOB egomi_command_plugins ${PROJECT_SOURCE_DIR}/*/egomi-commands.bash)
foreach(plugin ${egomi_command_plugins})
  get_filename_component(component_dir ${plugin} DIRECTORY)
  get_filename_component(component ${component_dir} NAME)
  install(FILES ${plugin} DESTINATION ${CMAKE_INSTALL_DATADIR}/egomi/egomi-commands.d
    RENAME ${component}.bash)
endforeach()

# systemd unit templates and host roles, read by ./egomi install-systemd (docs/deploy.md).
install(DIRECTORY systemd/ DESTINATION ${CMAKE_INSTALL_DATADIR}/egomi/systemd)
install(DIRECTORY roles/ DESTINATION ${CMAKE_INSTALL_DATADIR}/egomi/roles)

# DDS Security templates and `./egomi security` (docs/security.md); the multi-host profile
# generator `./egomi dds-profiles` lives in dds/ (docs/multi_host.md).
install(DIRECTORY security/ DESTINATION ${CMAKE_INSTALL_DATADIR}/egomi/security)
install(FILES dds/commands.bash dds/egomi_discovery_server@.service DESTINATION ${CMAKE_INSTALL_DATADIR}/egomi/dds)

# egomi_launch (`./egomi up`), egomi_status (`./egomi status`) and the episode monitor of
# `./egomi demo` (docs/demo.md).
add_subdirectory(launcher)
add_subdirectory(episode)
