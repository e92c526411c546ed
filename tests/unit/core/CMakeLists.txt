pursuit_add_gtest(pursuit_core_tests LABEL unit
  SOURCES config_node_test.cpp seeding_test.cpp atomic_file_test.cpp
  LIBS pursuit::core)
