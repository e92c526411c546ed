pursuit_add_gtest(pursuit_transport_tests LABEL unit
  SOURCES dds_profile_test.cpp handshake_watch_test.cpp shm_cleanup_test.cpp qos_test.cpp
  LIBS pursuit::transport)
