pursuit_add_gtest(pursuit_in_process_tests LABEL integration
  SOURCES in_process_pipeline_test.cpp
  LIBS pursuit::services)
