# deploy/security checks (docs/security.md); shell tests, run as root (network namespaces).
#   deploy_security_init: `./egomi security init|verify`: files, modes, signatures, roles, bad
#     input, and Fast DDS accepting the granted domain and refusing another.
#   deploy_security_dds: four namespaces (robot, gpu, rig, intruder): intruders without or with
#     forged credentials read no camera frame and reach no driver; authorised peers do.
#   deploy_security_wss: nginx (TLS + API key) in front of the replay server; policy-check and
#     the gateway over wss://. Exit 77 = skipped, with the reason (no root, no nginx).
set(egomi_security_dir ${CMAKE_CURRENT_SOURCE_DIR})
foreach(t init dds wss)
  if(t STREQUAL "init")
    set(script init_test.sh)
  else()
    set(script ${t}_netns_test.sh)
  endif()
  add_test(NAME deploy_security_${t}
    COMMAND ${egomi_security_dir}/${script} $<TARGET_FILE_DIR:egomi_topic> ${PROJECT_SOURCE_DIR})
  set_tests_properties(deploy_security_${t} PROPERTIES LABELS integration TIMEOUT 300 SKIP_RETURN_CODE 77)
endforeach()
# The DDS case runs a dozen processes with encryption on every packet: alone on the machine.
set_tests_properties(deploy_security_dds PROPERTIES RUN_SERIAL TRUE)
# No RESOURCE_LOCK dev_shm: every process runs with a private /dev/shm (nothing in the host's).
