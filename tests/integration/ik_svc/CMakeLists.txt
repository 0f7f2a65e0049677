# ik_svc over real DDS: the service as a child process, target/ee in, joint commands out.
egomi_add_test(NAME ik_svc_dds_test SOURCES ik_svc_dds_test.cpp
  LIBS egomi_test_support egomi_ik LABEL integration TIMEOUT 120 LOCK dev_shm)
add_dependencies(ik_svc_dds_test egomi_ik_svc)
