# capture_svc/vr: the WebXR page server (Boost.Beast, HTTPS with a self-signed certificate
# and plain HTTP on localhost), the page itself (web/), and egomi_vr_svc: vr/frame in the
# robot convention and drive-by-wire gripper commands from the triggers.
find_package(Boost 1.74 REQUIRED)
find_package(OpenSSL REQUIRED)

# Pure pieces: the wire protocol, the clock-offset filter, the frame conversion, the
# drive-by-wire hold, the static-file mapping. No I/O beyond reading a file.
add_library(egomi_vr_protocol STATIC vr_protocol.cpp clock_offset_estimator.cpp vr_frame_converter.cpp
  drive_by_wire.cpp static_files.cpp)
target_include_directories(egomi_vr_protocol PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(egomi_vr_protocol PUBLIC egomi_math egomi_msgs nlohmann_json::nlohmann_json)
egomi_warnings(egomi_vr_protocol)

# The server and its certificate.
add_library(egomi_vr_server STATIC vr_server.cpp self_signed_certificate.cpp)
target_include_directories(egomi_vr_server PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(egomi_vr_server PUBLIC egomi_vr_protocol egomi_core Boost::boost OpenSSL::SSL
  OpenSSL::Crypto Threads::Threads)
egomi_warnings(egomi_vr_server)
# Boost.Asio 1.74 trips GCC 12's -Wnull-dereference once inlined (a false positive inside
# boost/asio/detail/impl/scheduler.ipp, see policy_gateway): off for the Asio file only.
set_source_files_properties(vr_server.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)

add_executable(egomi_vr_svc vr_main.cpp vr_service.cpp)
target_link_libraries(egomi_vr_svc PRIVATE egomi_vr_server egomi_dds)
egomi_warnings(egomi_vr_svc)

# The page: copied into the build tree's share/ (executables find it next to themselves,
# exactly as after install).
file(GLOB_RECURSE egomi_vr_web RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/web CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/web/*)
foreach(f ${egomi_vr_web})
  configure_file(web/${f} ${EGOMI_SHARE_DIR}/vr/${f} COPYONLY)
endforeach()

install(TARGETS egomi_vr_svc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY web/ DESTINATION ${CMAKE_INSTALL_DATADIR}/egomi/vr)
