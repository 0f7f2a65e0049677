# Guest tests: a test binary run inside a QEMU guest that boots Debian's stock kernel, with
# the CAN modules loaded and vcan0 up (tests/qemu/egomi-guest.sh, docs/qemu.md).
#
# egomi_add_guest_test(NAME n COMMAND <target-or-path> [args...] [TIMEOUT s]
#                      [FILES paths...] [MEMORY mb])
#   Registers ctest test n (label `qemu`, the only label) that boots the guest and runs the
#   command there with EGOMI_REQUIRE_CAN=1. A target name becomes $<TARGET_FILE:...>; its
#   shared libraries (ldd) and the loader are copied in. FILES are extra host paths (data,
#   configs, helper executables) copied to the same path in the guest. TIMEOUT (default
#   120 s) is ctest's; the guest itself is killed 15 s earlier so its console is printed.
#   The test passes iff the command exits 0 in the guest; it is reported Skipped (exit 77)
#   only when EGOMI_SKIP_QEMU=1 (`./egomi test --skip-qemu`).
#
# Usable from any folder processed after tests/qemu (tests/CMakeLists.txt adds it first), or
# include() this file (it registers the shared fixture once).
include_guard(GLOBAL)

set(EGOMI_GUEST_HARNESS ${CMAKE_CURRENT_LIST_DIR}/egomi-guest.sh CACHE INTERNAL
  "QEMU guest test harness")
set(EGOMI_GUEST_CACHE ${CMAKE_BINARY_DIR}/qemu CACHE INTERNAL
  "kernel, modules and base initramfs of the QEMU guest tests")

# The base image (kernel download, vmlinux, modules, busybox initramfs, KVM/TCG choice and a
# self-test boot) is built once by this fixture, so parallel guest tests never race it.
add_test(NAME qemu_base_image
  COMMAND ${EGOMI_GUEST_HARNESS} prepare --cache ${EGOMI_GUEST_CACHE})
set_tests_properties(qemu_base_image PROPERTIES LABELS qemu TIMEOUT 900 SKIP_RETURN_CODE 77
  FIXTURES_SETUP egomi_qemu_base)

function(egomi_add_guest_test)
  cmake_parse_arguments(G "" "NAME;TIMEOUT;MEMORY" "COMMAND;FILES" ${ARGN})
  if(NOT G_NAME OR NOT G_COMMAND)
    message(FATAL_ERROR "egomi_add_guest_test: NAME and COMMAND are required")
  endif()
  if(G_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "egomi_add_guest_test(${G_NAME}): unknown arguments ${G_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT G_TIMEOUT)
    set(G_TIMEOUT 120)
  endif()
  if(G_TIMEOUT LESS 30)
    message(FATAL_ERROR "egomi_add_guest_test(${G_NAME}): TIMEOUT must be at least 30 s")
  endif()
  if(NOT G_MEMORY)
    set(G_MEMORY 512)
  endif()
  math(EXPR guest_timeout "${G_TIMEOUT} - 15")
  list(POP_FRONT G_COMMAND exe)
  if(TARGET ${exe})
    set(exe $<TARGET_FILE:${exe}>)
  endif()
  set(files)
  foreach(f ${G_FILES})
    list(APPEND files --file ${f})
  endforeach()
  add_test(NAME ${G_NAME}
    COMMAND ${EGOMI_GUEST_HARNESS} run --cache ${EGOMI_GUEST_CACHE} --timeout ${guest_timeout}
      --memory ${G_MEMORY} ${files} -- ${exe} ${G_COMMAND})
  # RUN_SERIAL: an emulated guest keeps a core busy for its whole run, which would otherwise
  # stand in for a slow driver in the host's timing tests running beside it.
  set_tests_properties(${G_NAME} PROPERTIES LABELS qemu TIMEOUT ${G_TIMEOUT}
    SKIP_RETURN_CODE 77 FIXTURES_REQUIRED egomi_qemu_base RUN_SERIAL TRUE)
endfunction()
