# capture_svc/vr unit tests: the page protocol's parser (every rejection), the OpenXR ->
# robot frame conversion of whole frames, the minimum-RTT clock-offset filter, the
# drive-by-wire hold and timeout, the static-file mapping and the self-signed certificate.
egomi_add_test(NAME capture_vr_unit_test
  SOURCES vr_protocol_test.cpp vr_frame_converter_test.cpp clock_offset_estimator_test.cpp
          drive_by_wire_test.cpp static_files_test.cpp self_signed_certificate_test.cpp
  LIBS egomi_vr_server LABEL unit)
