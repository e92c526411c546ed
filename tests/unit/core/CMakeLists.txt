pursuit_add_gtest(pursuit_core_tests LABEL unit
  SOURCES config_node_test.cpp seeding_test.cpp atomic_file_test.cpp sha256_test.cpp
          checkpoint_store_test.cpp base64_test.cpp eviction_test.cpp logging_test.cpp
          work_sharing_test.cpp
  LIBS pursuit::core nlohmann_json::nlohmann_json)
