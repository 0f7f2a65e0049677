# deploy/systemd checks (docs/deploy.md). Both need the whole build installed (cmake --install).
#   deploy_systemd_units: unit directives, roles, install-systemd into a scratch root, every
#     installed config through --check-config, and `systemd-analyze verify` with no warning.
#   deploy_systemd_nspawn: real systemd, booted in a debootstrapped Debian 12 container
#     (root file system cached in <build>/deploy_systemd); exit 77 = skipped, with the reason.
add_test(NAME deploy_systemd_units
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/units_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(deploy_systemd_units PROPERTIES LABELS integration TIMEOUT 180)
add_test(NAME deploy_systemd_nspawn
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/nspawn_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(deploy_systemd_nspawn PROPERTIES LABELS integration TIMEOUT 900 RUN_SERIAL TRUE
  SKIP_RETURN_CODE 77)
