pursuit_add_gtest(pursuit_transport_tests LABEL unit
  SOURCES shm_cleanup_test.cpp
  LIBS pursuit::transport)
